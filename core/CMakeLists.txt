# seedumi_core: the domain in plain C++20. No Qt here, by design: everything
# in core runs and is tested headless. Every .cpp under core/ belongs to it.
file(GLOB_RECURSE core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# core/learn/ (libtorch) is its own library: a TU with torch headers costs
# ~20 s and 1.4 GB to compile, and only the learning code should pay that.
list(FILTER core_sources EXCLUDE REGEX "/core/(learn|calibration)/")
add_library(seedumi_core STATIC ${core_sources})
seedumi_layer(seedumi_core core)
find_package(ZLIB REQUIRED)
# zstd: the zarr export's chunk codec (numcodecs' Zstd decodes it; core/export/zarr_metadata.cpp).
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
target_link_libraries(seedumi_core
  PUBLIC Threads::Threads nlohmann_json::nlohmann_json
  PRIVATE HDF5::HDF5 SQLite::SQLite3 PkgConfig::FFMPEG ZLIB::ZLIB PkgConfig::ZSTD
          urdfdom::urdfdom_model assimp::assimp Eigen3::Eigen)
seedumi_warnings(seedumi_core)
# The policy-image resize is the export's hot loop (bench_export). GCC 12's -O2 cost model
# leaves its row loops scalar; the dynamic model vectorises them (2x faster, same pixels).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/export/image_resize.cpp PROPERTIES
  COMPILE_OPTIONS -fvect-cost-model=dynamic)

# Which build wrote a file (core/build_info.hpp): the version and the git revision at configure
# time, on one source file so a new revision recompiles only that file.
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse --short=12 HEAD
                OUTPUT_VARIABLE seedumi_git_revision OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE git_result)
if(NOT git_result EQUAL 0 OR NOT seedumi_git_revision)
  set(seedumi_git_revision unknown)
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/build_info.cpp PROPERTIES
  COMPILE_DEFINITIONS "SEEDUMI_VERSION=\"${PROJECT_VERSION}\";SEEDUMI_GIT_REVISION=\"${seedumi_git_revision}\"")

add_subdirectory(learn)
add_subdirectory(calibration)
