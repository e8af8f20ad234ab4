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
  artifact_regressor.cpp
  # Rollouts (issue 13): a torch.jit-exported ACT or DP policy run in process.
  torchscript_policy.cpp)
seedumi_layer(seedumi_learn core)
# Torch is PRIVATE so users compile without its headers; its libs still propagate for linking
# because the library is static.
target_link_libraries(seedumi_learn PUBLIC seedumi_core PRIVATE ${TORCH_LIBRARIES} ${CMAKE_DL_LIBS})
# Torch's include dirs as SYSTEM so our warning flags do not fire inside its headers.
target_include_directories(seedumi_learn SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
seedumi_warnings(seedumi_learn)

