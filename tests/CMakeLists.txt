# The whole suite, one folder per layer of the tree (tests/<layer>/ mirrors <layer>/), every
# test registered by seedumi_add_tests (cmake/SeedumiTests.cmake).
# core: GoogleTest, no Qt, no drivers.
seedumi_add_tests(core KIND gtest LIBS seedumi_core)
seedumi_add_tests(core/eval KIND gtest LIBS seedumi_core LABEL eval)
seedumi_add_tests(learn KIND gtest LIBS seedumi_learn TIMEOUT 600)

# drivers: GoogleTest against pseudo-terminals, local fake servers and files.
seedumi_add_tests(drivers KIND gtest LIBS seedumi_drivers seedumi_core)
seedumi_add_tests(drivers/realman KIND gtest LIBS seedumi_drivers Eigen3::Eigen LABEL drivers)
seedumi_add_tests(drivers/replay KIND gtest LIBS seedumi_drivers LABEL drivers)
seedumi_add_tests(drivers/rig KIND gtest LIBS seedumi_drivers LABEL drivers)
seedumi_add_tests(drivers/uvc KIND gtest LIBS seedumi_drivers LABEL drivers)
seedumi_add_tests(drivers/serial KIND gtest LIBS seedumi_drivers_serial util LABEL drivers)
seedumi_add_tests(drivers/policy KIND gtest LIBS seedumi_drivers_policy LABEL drivers TIMEOUT 120)
seedumi_add_tests(drivers/sim KIND gtest LIBS seedumi_drivers_sim mujoco::mujoco)
seedumi_add_tests(drivers/sim_camera KIND gtest LIBS seedumi_drivers_sim_camera seedumi_drivers_sim
                  OpenCV::imgcodecs)

# app: the pipelines headless, the CLI's commands in-process, then end-to-end runs of the
# real executables (tests/app/CMakeLists.txt).
seedumi_add_tests(app/pipelines/calibration KIND gtest LIBS seedumi_pipelines LABEL calibration)
seedumi_add_tests(app/pipelines/teleop KIND gtest LIBS seedumi_pipelines LABEL teleop)
seedumi_add_tests(app/pipelines/collect KIND gtest LIBS seedumi_pipelines LABEL collect)
seedumi_add_tests(app/pipelines/rollout KIND gtest LIBS seedumi_pipelines LABEL rollout)
# The CLI's commands in-process: `seedumi encoders` against a pty, `calibrate replay` over the
# pipeline it drives.
seedumi_add_tests(app/cli KIND gtest LIBS seedumi_cli_calibrate util LABEL cli)
add_subdirectory(app)

# widgets: QtTest on the offscreen platform (tests/widgets/CMakeLists.txt).
add_subdirectory(widgets)

# The layering and the one clang-format style (tests/layering/CMakeLists.txt).
add_subdirectory(layering)

# The TorchScript policy test writes its tiny module with libtorch's C++ API: it needs torch's
# headers, which seedumi_learn keeps private.
if(TARGET learn_test_torchscript_policy)
  find_package(Torch REQUIRED)
  target_include_directories(learn_test_torchscript_policy SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
  target_link_libraries(learn_test_torchscript_policy PRIVATE ${TORCH_LIBRARIES})
endif()
