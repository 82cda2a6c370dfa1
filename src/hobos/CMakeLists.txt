# Layers, bottom to top; a layer links only layers below it (DESIGN.md).
add_library(hobos_core INTERFACE)
add_library(hobos::core ALIAS hobos_core)
target_include_directories(hobos_core INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hobos_core INTERFACE Eigen3::Eigen)

hobos_add_layer(tsdf DEPS hobos::core TBB::tbb PRIVATE PkgConfig::ZSTD)
hobos_add_layer(manifold DEPS hobos::tsdf)
hobos_add_layer(sim DEPS hobos::core PRIVATE embree)
hobos_add_layer(io DEPS hobos::manifold hobos::sim ${OpenCV_LIBS} nlohmann_json::nlohmann_json
                PRIVATE assimp::assimp yaml-cpp tinyxml2::tinyxml2)
hobos_add_layer(mission DEPS hobos::io hobos::sim)
