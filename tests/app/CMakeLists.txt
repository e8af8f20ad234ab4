# End-to-end tests that drive the real executables on the simulated rigs. Serial: the crash
# test measures loss against wall-clock instants, and a parallel test competing for the two
# cores would measure the machine instead.
seedumi_add_tests(app KIND gtest LIBS seedumi_core nlohmann_json::nlohmann_json
                  DEFINITIONS SEEDUMI_CLI="$<TARGET_FILE:seedumi>" DEPENDS seedumi
                  TIMEOUT 900 SERIAL)

# The eval campaign test writes its TorchScript policy with libtorch's C++ API (as
# tests/learn/test_torchscript_policy.cpp does): it needs torch's headers and libraries.
if(TARGET app_test_cli_eval)
  find_package(Torch REQUIRED)
  target_include_directories(app_test_cli_eval SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
  target_link_libraries(app_test_cli_eval PRIVATE ${TORCH_LIBRARIES})
endif()
