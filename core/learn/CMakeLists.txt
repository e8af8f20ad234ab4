# seedumi_learn: the encoder-to-command mapping (libtorch, CPU). Not part of seedumi_core:
# a TU with torch headers costs ~20 s and 1.4 GB, so only the .cpp files here include torch,
# and the public headers (mlp_regressor.hpp, mapping_model.hpp, mapping_finetune.hpp,
# artifact_regressor.hpp) are torch-free.
set(Torch_DIR /usr/lib/x86_64-linux-gnu/cmake/Torch CACHE PATH "libtorch CMake config")
# Debian's libtorch 1.13 is CPU-only; keep its config from probing for CUDA.
set(USE_CUDA OFF CACHE BOOL "" FORCE)
find_package(Torch REQUIRED)

add_library(seedumi_learn STATIC
  mlp_regressor.cpp
  mapping_model.cpp
  mapping_finetune.cpp
  artifact_regressor.cpp)
target_include_directories(seedumi_learn PUBLIC ${PROJECT_SOURCE_DIR})
# Torch is PRIVATE so users compile without its headers; its libs still propagate for linking
# because the library is static.
target_link_libraries(seedumi_learn PUBLIC seedumi_core PRIVATE ${TORCH_LIBRARIES} ${CMAKE_DL_LIBS})
# Torch's include dirs as SYSTEM so our warning flags do not fire inside its headers.
target_include_directories(seedumi_learn SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
seedumi_warnings(seedumi_learn)

if(SEEDUMI_BUILD_TESTS)
  file(GLOB learn_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/learn/test_*.cpp)
  foreach(src ${learn_tests})
    get_filename_component(name ${src} NAME_WE)
    set(target learn_${name})
    add_executable(${target} ${src})
    target_link_libraries(${target} PRIVATE seedumi_learn GTest::gtest GTest::gtest_main)
    target_compile_definitions(${target} PRIVATE
      SEEDUMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SEEDUMI_BINARY_DIR="${PROJECT_BINARY_DIR}")
    seedumi_warnings(${target})
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS learn TIMEOUT 600)
  endforeach()
endif()

if(SEEDUMI_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/learn_bench.cpp)
  add_executable(learn_bench ${PROJECT_SOURCE_DIR}/bench/learn_bench.cpp)
  target_link_libraries(learn_bench PRIVATE seedumi_learn)
  seedumi_warnings(learn_bench)
endif()
