find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per layer folder, from every .cpp in it.
foreach(layer core tsdf manifold align query plan deploy vision explore agent io sim mission net)
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(test_sources)
    add_executable(test_${layer} ${test_sources})
    if(layer STREQUAL "net")  # net is usable without mapping: its tests link only it
      target_link_libraries(test_${layer} PRIVATE hobos::net_transport GTest::gtest_main)
    elseif(layer STREQUAL "deploy")  # deploy uses only core: its tests link only it
      target_link_libraries(test_${layer} PRIVATE hobos::deploy GTest::gtest_main)
    elseif(layer STREQUAL "vision")  # vision uses only core and OpenCV; sim renders test
      # objects and io reads the real images
      target_link_libraries(test_${layer} PRIVATE hobos::vision hobos::sim hobos::io
                                                  GTest::gtest_main)
    else()
      target_link_libraries(test_${layer} PRIVATE hobos::mission GTest::gtest_main)
    endif()
    target_include_directories(test_${layer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    hobos_warnings(test_${layer})
    # Named <layer>.<Suite>.<Test>, so that `ctest -R <layer>` runs one layer's tests.
    gtest_discover_tests(test_${layer} TEST_PREFIX "${layer}." DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# The fleet test starts `hobos robot` processes.
if(TARGET test_mission)
  add_dependencies(test_mission hobos)
  target_compile_definitions(test_mission PRIVATE HOBOS_CLI="$<TARGET_FILE:hobos>")
endif()

# The export tests read map_server's YAML with yaml-cpp, as map_server does
# (support/export_readers.h).
foreach(layer io mission)
  if(TARGET test_${layer})
    target_link_libraries(test_${layer} PRIVATE yaml-cpp)
  endif()
endforeach()

# The sensor tests count SIFT keypoints in simulated colour images.
if(TARGET test_sim)
  target_link_libraries(test_sim PRIVATE opencv_features2d)
endif()

# The vision tests read real images from the shared data folder when it is there (HOBOS_DATA, or
# ../shared/data beside the source tree); without it they skip.
if(TARGET test_vision)
  target_compile_definitions(test_vision
                             PRIVATE HOBOS_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
endif()

# libFuzzer targets (HOBOS_FUZZ=ON with Clang): fuzz_frame_decoder for HOBOSnet's frames.
if(HOBOS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HOBOS_FUZZ needs Clang (-fsanitize=fuzzer)")
  endif()
  add_executable(fuzz_frame_decoder fuzz/frame_decoder_fuzzer.cpp)
  target_link_libraries(fuzz_frame_decoder PRIVATE hobos::net)
  target_compile_options(fuzz_frame_decoder PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_frame_decoder PRIVATE -fsanitize=fuzzer,address,undefined)
  hobos_warnings(fuzz_frame_decoder)
  # Its seeds: one input of every message (scripts/fuzz writes them before each run).
  add_executable(frame_decoder_seeds fuzz/frame_decoder_seeds.cpp)
  target_link_libraries(frame_decoder_seeds PRIVATE hobos::net)
  hobos_warnings(frame_decoder_seeds)
endif()
