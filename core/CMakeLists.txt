# seedumi_core: the domain in plain C++20. No Qt here, by design: everything
# in core runs and is tested headless. Every .cpp under core/ belongs to it.
file(GLOB_RECURSE core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# core/learn/ (libtorch) is its own library: a TU with torch headers costs
# ~20 s and 1.4 GB to compile, and only the learning code should pay that.
list(FILTER core_sources EXCLUDE REGEX "/core/learn/")
add_library(seedumi_core STATIC ${core_sources})
target_include_directories(seedumi_core PUBLIC ${PROJECT_SOURCE_DIR})
find_package(ZLIB REQUIRED)
target_link_libraries(seedumi_core
  PUBLIC Threads::Threads nlohmann_json::nlohmann_json
  PRIVATE HDF5::HDF5 SQLite::SQLite3 PkgConfig::FFMPEG ZLIB::ZLIB
          urdfdom::urdfdom_model assimp::assimp Eigen3::Eigen)
seedumi_warnings(seedumi_core)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/learn/CMakeLists.txt)
  add_subdirectory(learn)
endif()
