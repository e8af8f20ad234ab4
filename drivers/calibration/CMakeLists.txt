# seedumi_calibration: the end-to-end calibration pipeline on the sim rig (babbling, f_θ0,
# paired replay, g_φ, Eq. 1 fine-tuning, held-out evaluation).
add_library(seedumi_calibration STATIC calibration_pipeline.cpp calibration_session.cpp calibration_data.cpp
                                       mapping_validation.cpp)
target_include_directories(seedumi_calibration PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(seedumi_calibration PUBLIC seedumi_drivers_sim seedumi_learn seedumi_core)
seedumi_warnings(seedumi_calibration)

if(SEEDUMI_BUILD_TESTS)
  file(GLOB calib_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/drivers/calibration/test_*.cpp)
  foreach(src ${calib_tests})
    get_filename_component(name ${src} NAME_WE)
    set(target drivers_calibration_${name})
    add_executable(${target} ${src})
    target_link_libraries(${target} PRIVATE seedumi_calibration GTest::gtest GTest::gtest_main)
    target_compile_definitions(${target} PRIVATE SEEDUMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 SEEDUMI_BINARY_DIR="${PROJECT_BINARY_DIR}")
    seedumi_warnings(${target})
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS calibration TIMEOUT 300)
  endforeach()
endif()

# Paired replay over the catalog (human_demo -> robot_replay episodes) and D_map alignment.
target_sources(seedumi_calibration PRIVATE paired_replay_catalog.cpp paired_dataset.cpp)

# The staged calibration commands over recorded episodes (babble, fit, finetune, evaluate).
target_sources(seedumi_calibration PRIVATE catalog_recording.cpp mapping_store.cpp
                                           catalog_babbling.cpp catalog_fit.cpp
                                           catalog_evaluate.cpp)

# The CLI's `calibrate replay` is tested here with the pipeline it drives (app/ is always built).
if(TARGET drivers_calibration_test_calibrate_replay_cli)
  target_sources(drivers_calibration_test_calibrate_replay_cli
                 PRIVATE ${PROJECT_SOURCE_DIR}/app/cli/cmd_calibrate_replay.cpp)
  target_link_libraries(drivers_calibration_test_calibrate_replay_cli PRIVATE seedumi_cli_lib)
endif()
