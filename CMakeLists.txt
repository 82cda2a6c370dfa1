cmake_minimum_required(VERSION 3.25)
project(hobos VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Release unless the caller chooses otherwise (-DCMAKE_BUILD_TYPE=Debug).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HOBOS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HOBOS_BUILD_BENCH "Build the benchmarks under bench/" ON)
option(HOBOS_FUZZ "Build the libFuzzer targets (Clang only; tests/fuzz/)" OFF)
option(HOBOS_TSAN "Build with ThreadSanitizer (-fsanitize=thread)" OFF)
if(HOBOS_FUZZ)  # coverage for libFuzzer and sanitizers in every target; the fuzzers link libFuzzer
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HOBOS_TSAN)
  add_compile_options(-fsanitize=thread)
  add_link_options(-fsanitize=thread)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
# The vision layer: features2d (SIFT, matchers), flann (the view map index), calib3d
# (essential matrices, for checks), imgproc and imgcodecs.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs imgproc flann features2d calib3d)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(ompl REQUIRED)
find_package(nanoflann REQUIRED)  # k-d trees for ICP (align layer, private)
find_package(Ceres REQUIRED)  # the pose graph over patches (align layer, private)
# OMPL's config also lists Boost's and ODE's development libraries, which libompl itself
# already links: take only libompl.
list(GET OMPL_LIBRARIES 0 HOBOS_OMPL_LIBRARY)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
# HOBOSnet (net layer): protobuf messages in frames authenticated with libsodium.
find_package(Protobuf REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
find_package(Boost 1.74 REQUIRED)  # Asio, for HOBOSnet's socket transport
find_package(Threads REQUIRED)

# Warnings for our own targets only.
function(hobos_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()

# hobos_add_layer(<name> DEPS ...): one library target per layer (DESIGN.md), built from
# the .cpp files of src/hobos/<name>/.
function(hobos_add_layer name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/hobos/${name}/*.cpp)
  if(NOT sources)  # a layer with headers only (or none yet)
    add_library(hobos_${name} INTERFACE)
    add_library(hobos::${name} ALIAS hobos_${name})
    target_include_directories(hobos_${name} INTERFACE ${PROJECT_SOURCE_DIR}/src)
    list(REMOVE_ITEM ARG_DEPS PRIVATE PUBLIC)
    target_link_libraries(hobos_${name} INTERFACE ${ARG_DEPS})
    return()
  endif()
  add_library(hobos_${name} ${sources})
  add_library(hobos::${name} ALIAS hobos_${name})
  target_include_directories(hobos_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(hobos_${name} PUBLIC ${ARG_DEPS})
  hobos_warnings(hobos_${name})
endfunction()

add_subdirectory(src/hobos)
add_subdirectory(apps)

if(HOBOS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HOBOS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
