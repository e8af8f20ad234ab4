cmake_minimum_required(VERSION 3.25)
project(seedumi VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(SEEDUMI_BUILD_TESTS "Build the test suite" ON)
option(SEEDUMI_BUILD_BENCH "Build the benchmarks" ON)

# Warnings apply to our own targets only, never to third-party headers.
function(seedumi_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                            -Wold-style-cast -Wcast-align -Wconversion -Wno-sign-conversion)
endfunction()

find_package(Threads REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Test)
include(${PROJECT_SOURCE_DIR}/cmake/SeedumiDependencies.cmake)
include(${PROJECT_SOURCE_DIR}/cmake/SeedumiLayers.cmake)
include(${PROJECT_SOURCE_DIR}/cmake/SeedumiTests.cmake)

set(CMAKE_AUTOMOC_RELAXED_MODE OFF)

if(SEEDUMI_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(core)
add_subdirectory(drivers)
add_subdirectory(widgets)
add_subdirectory(app)
if(SEEDUMI_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SEEDUMI_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# Every target exists now: refuse any link that runs up the layers (docs/ARCHITECTURE.md).
seedumi_check_layer_links()
