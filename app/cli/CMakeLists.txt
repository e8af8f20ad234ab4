# seedumi: the command-line tool for scripts and CI. The same pipelines as the studio,
# headless.
add_library(seedumi_cli_lib STATIC cli_context.cpp cmd_record.cpp cmd_catalog.cpp cmd_inspect.cpp
                                   json_views.cpp cmd_encoders.cpp cmd_rig.cpp cmd_mapping.cpp
                                   stop_signals.cpp cancel_watch.cpp key_estop.cpp)
seedumi_layer(seedumi_cli_lib cli)
target_link_libraries(seedumi_cli_lib PUBLIC seedumi_drivers_all seedumi_drivers_sim
                                             seedumi_drivers_serial seedumi_drivers seedumi_core
                                             CLI11::CLI11)
seedumi_warnings(seedumi_cli_lib)

# `seedumi calibrate` over the calibration pipeline (libtorch), a library so its tests link the
# commands as the tool does. Ctrl-C stays a clean stop with libtorch's threads because
# stop_signals.cpp uses a handler, not thread masks.
add_library(seedumi_cli_calibrate STATIC cmd_calibrate.cpp cmd_calibrate_replay.cpp
                                         cmd_calibrate_stages.cpp cmd_calibrate_study.cpp cmd_export.cpp cmd_teleop.cpp
                                         cmd_collect.cpp cmd_rollout.cpp
                                         cmd_eval.cpp operator_keys.cpp)
seedumi_layer(seedumi_cli_calibrate cli)
target_link_libraries(seedumi_cli_calibrate PUBLIC seedumi_cli_lib seedumi_pipelines
                                                    seedumi_drivers_policy)
seedumi_warnings(seedumi_cli_calibrate)

add_executable(seedumi main.cpp)
seedumi_layer(seedumi cli)
target_link_libraries(seedumi PRIVATE seedumi_cli_calibrate seedumi_cli_lib)
seedumi_warnings(seedumi)

# seedumi-calibrate is the same command on its own.
add_executable(seedumi-calibrate calibrate_main.cpp)
seedumi_layer(seedumi-calibrate cli)
target_link_libraries(seedumi-calibrate PRIVATE seedumi_cli_calibrate seedumi_cli_lib)
seedumi_warnings(seedumi-calibrate)
