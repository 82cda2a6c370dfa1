file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(hobos ${app_sources})
target_link_libraries(hobos PRIVATE hobos::mission CLI11::CLI11)
hobos_warnings(hobos)
