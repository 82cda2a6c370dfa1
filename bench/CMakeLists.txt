# Benchmarks. Open3D is only a baseline to compare against: linked here when found,
# never by the library.

# tsdf_vs_open3d: HOBOS's TSDF integration against Open3D's ScalableTSDFVolume on RGB-D
# frames. Without Open3D it is built as a HOBOS-only variant of the same program.
find_package(Open3D QUIET)
find_package(OpenMP QUIET COMPONENTS CXX)

add_executable(tsdf_vs_open3d tsdf_vs_open3d.cpp)
target_link_libraries(tsdf_vs_open3d PRIVATE hobos::io hobos::tsdf CLI11::CLI11
                                             nlohmann_json::nlohmann_json)
hobos_warnings(tsdf_vs_open3d)

if(Open3D_FOUND AND OpenMP_CXX_FOUND)
  message(STATUS "tsdf_vs_open3d: comparing against Open3D ${Open3D_VERSION}")
  # Only this object sees Open3D's headers (system headers, as for every imported target);
  # it gets -Wall -Wextra but not -Wpedantic.
  add_library(tsdf_bench_open3d OBJECT open3d_tsdf_runner.cpp)
  target_link_libraries(tsdf_bench_open3d PRIVATE hobos::core Open3D::Open3D
                                                  OpenMP::OpenMP_CXX)
  target_compile_options(tsdf_bench_open3d PRIVATE -Wall -Wextra)
  target_compile_definitions(tsdf_bench_open3d PRIVATE HOBOS_WITH_OPEN3D)
  target_compile_definitions(tsdf_vs_open3d PRIVATE HOBOS_WITH_OPEN3D)
  target_link_libraries(tsdf_vs_open3d PRIVATE tsdf_bench_open3d $<LINK_ONLY:Open3D::Open3D>
                                               $<LINK_ONLY:OpenMP::OpenMP_CXX>)
else()
  message(STATUS "tsdf_vs_open3d: Open3D (or OpenMP) not found, building the HOBOS-only variant")
endif()

# sim_render: the simulator's depth rendering speed (carpark world, one thread).
add_executable(sim_render sim_render.cpp)
target_link_libraries(sim_render PRIVATE hobos::sim CLI11::CLI11)
hobos_warnings(sim_render)

# grid_planner_bench: D* Lite and D* incremental repair vs planning from scratch (and A*).
add_executable(grid_planner_bench grid_planner_bench.cpp)
target_link_libraries(grid_planner_bench PRIVATE hobos::plan CLI11::CLI11)
hobos_warnings(grid_planner_bench)

# query_bench: Eq. (4) collision check and closest-obstacle query speed on a carpark map.
add_executable(query_bench query_bench.cpp)
target_link_libraries(query_bench PRIVATE hobos::query hobos::sim CLI11::CLI11)
hobos_warnings(query_bench)

# lazy_prm_bench: one-to-many Lazy-PRM* in the carpark against the paper's time budget.
add_executable(lazy_prm_bench lazy_prm_bench.cpp)
target_link_libraries(lazy_prm_bench PRIVATE hobos::plan hobos::sim CLI11::CLI11)
hobos_warnings(lazy_prm_bench)

# explore_grid_bench: exploration grid marking, utility, intentions (paper bits vs side table),
# merge and codec.
add_executable(explore_grid_bench explore_grid_bench.cpp)
target_link_libraries(explore_grid_bench PRIVATE hobos::explore CLI11::CLI11)
hobos_warnings(explore_grid_bench)

# icp_bench: the align layer's point-to-plane ICP on carpark patch pairs, against Open3D's
# RegistrationICP when Open3D is found (HOBOS only otherwise).
add_executable(icp_bench icp_bench.cpp)
target_link_libraries(icp_bench PRIVATE hobos::align hobos::sim CLI11::CLI11)
hobos_warnings(icp_bench)
if(Open3D_FOUND AND OpenMP_CXX_FOUND)
  message(STATUS "icp_bench: comparing against Open3D ${Open3D_VERSION}")
  # As for tsdf_vs_open3d: only this object sees Open3D's headers.
  add_library(icp_bench_open3d OBJECT open3d_icp_runner.cpp)
  target_link_libraries(icp_bench_open3d PRIVATE hobos::core Open3D::Open3D OpenMP::OpenMP_CXX)
  target_compile_options(icp_bench_open3d PRIVATE -Wall -Wextra)
  target_compile_definitions(icp_bench PRIVATE HOBOS_WITH_OPEN3D)
  target_link_libraries(icp_bench PRIVATE icp_bench_open3d $<LINK_ONLY:Open3D::Open3D>
                                          $<LINK_ONLY:OpenMP::OpenMP_CXX>)
else()
  message(STATUS "icp_bench: Open3D (or OpenMP) not found, building the HOBOS-only variant")
endif()

# net_fleet_sim: HOBOSnet in a sparse mobile fleet on a fake clock (in-process network of the
# net tests): delivery of fleet items, latency and traffic, two-hop (paper) against epidemic.
add_executable(net_fleet_sim net_fleet_sim.cpp)
target_link_libraries(net_fleet_sim PRIVATE hobos::net CLI11::CLI11)
target_include_directories(net_fleet_sim PRIVATE ${PROJECT_SOURCE_DIR}/tests)
hobos_warnings(net_fleet_sim)

# net_codec_bench: HOBOSnet frame encoding and decoding speed and overhead.
add_executable(net_codec_bench net_codec_bench.cpp)
target_link_libraries(net_codec_bench PRIVATE hobos::net CLI11::CLI11)
hobos_warnings(net_codec_bench)

# net_loopback_bench: HOBOSnet on loopback sockets, many nodes in one process: delivery,
# latency, traffic, memory.
add_executable(net_loopback_bench net_loopback_bench.cpp)
target_link_libraries(net_loopback_bench PRIVATE hobos::net_transport CLI11::CLI11)
hobos_warnings(net_loopback_bench)

# deploy_bench: Potts-model area deployment against the geodesic Voronoi (Lloyd) baseline on the
# HOBOS paper's U-shaped map and map with holes.
add_executable(deploy_bench deploy_bench.cpp)
target_link_libraries(deploy_bench PRIVATE hobos::deploy CLI11::CLI11)
hobos_warnings(deploy_bench)

# vision_bench: Markov localization (HMM, Eqs. 1-4) against the naive best-view match on the
# 7-Scenes redkitchen sequence, with simulated occlusions by people.
add_executable(vision_bench vision_bench.cpp)
target_link_libraries(vision_bench PRIVATE hobos::vision hobos::io hobos::sim CLI11::CLI11)
hobos_warnings(vision_bench)

# isa_reproducibility: how far the ray caster and SIFT depend on the CPU's instruction set.
add_executable(isa_reproducibility isa_reproducibility.cpp)
target_link_libraries(isa_reproducibility PRIVATE hobos::sim hobos::vision embree ${OpenCV_LIBS}
                                                  CLI11::CLI11)
hobos_warnings(isa_reproducibility)
