# Layers, bottom to top; a layer links only layers below it (DESIGN.md).
add_library(hobos_core INTERFACE)
add_library(hobos::core ALIAS hobos_core)
target_include_directories(hobos_core INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hobos_core INTERFACE Eigen3::Eigen)

hobos_add_layer(tsdf DEPS hobos::core TBB::tbb PRIVATE PkgConfig::ZSTD)
hobos_add_layer(manifold DEPS hobos::tsdf)
hobos_add_layer(align DEPS hobos::manifold PRIVATE nanoflann::nanoflann Ceres::ceres)
hobos_add_layer(query DEPS hobos::manifold)
hobos_add_layer(plan DEPS hobos::query ${HOBOS_OMPL_LIBRARY})
if(TARGET hobos_plan AND NOT "${OMPL_INCLUDE_DIRS}" STREQUAL "")
  get_target_property(plan_type hobos_plan TYPE)
  if(plan_type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(hobos_plan SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  else()
    target_include_directories(hobos_plan SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
  endif()
endif()
# Area deployment (Potts model, Voronoi baseline): a floor-plan grid of its own, only core.
hobos_add_layer(deploy DEPS hobos::core)
# Vision localization and object recognition (SIFT, HMM, planar essential matrix): core and
# OpenCV only; OpenCV types stay out of its public headers.
hobos_add_layer(vision DEPS hobos::core ${OpenCV_LIBS})
hobos_add_layer(explore DEPS hobos::plan PRIVATE PkgConfig::ZSTD)
# HOBOSnet: uses only core; protobuf and libsodium stay private to its codec.
hobos_add_layer(net DEPS hobos::core PRIVATE protobuf::libprotobuf PkgConfig::SODIUM)
# protoc names the schema net/hobosnet.proto (relative to this folder): generating under
# generated/hobos lets the codec include "hobos/net/hobosnet.pb.h" like every other header.
protobuf_generate(TARGET hobos_net LANGUAGE cpp
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated/hobos
                  PROTOS ${CMAKE_CURRENT_SOURCE_DIR}/net/hobosnet.proto)
target_include_directories(hobos_net PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated
                                             ${CMAKE_CURRENT_BINARY_DIR}/generated/hobos)
# HOBOSnet over a simulated radio (a link model and the caller's clock): no I/O, in the layer.
target_sources(hobos_net PRIVATE net/transport/radio_transport.cpp)
# HOBOSnet's real transport (Boost.Asio sockets), apart so that the state machine has none.
add_library(hobos_net_transport net/transport/asio_transport.cpp net/transport/frame_stream.cpp)
add_library(hobos::net_transport ALIAS hobos_net_transport)
target_link_libraries(hobos_net_transport PUBLIC hobos::net Boost::headers Threads::Threads)
hobos_warnings(hobos_net_transport)
# The agent carries its messages over HOBOSnet (agent/fleet_link.h).
hobos_add_layer(agent DEPS hobos::explore hobos::align hobos::net hobos::vision)
hobos_add_layer(sim DEPS hobos::core PRIVATE embree)
# io reads and writes the files of the layers below it, the vision layer's images among them
# (io/image_file.h, io/object_database_file.h).
hobos_add_layer(io DEPS hobos::manifold hobos::sim hobos::vision ${OpenCV_LIBS} nlohmann_json::nlohmann_json
                PRIVATE assimp::assimp yaml-cpp tinyxml2::tinyxml2)
hobos_add_layer(mission DEPS hobos::io hobos::sim hobos::agent hobos::deploy hobos::net_transport PRIVATE yaml-cpp)
# report.html embeds three.js (web/node_modules) and the page's script and style (web/).
include(${PROJECT_SOURCE_DIR}/cmake/HobosReportAssets.cmake)
hobos_embed_report_assets(hobos_mission)
