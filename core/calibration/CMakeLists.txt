# seedumi_calibration_types: the calibration pipeline's plain types (options, report, progress,
# verdict). Its own library because the report holds learned models (seedumi_learn), which
# itself builds on seedumi_core.
add_library(seedumi_calibration_types STATIC calibration_report_io.cpp calibration_types.cpp
                                             mapping_verdict.cpp robot_check.cpp)
seedumi_layer(seedumi_calibration_types core)
target_link_libraries(seedumi_calibration_types PUBLIC seedumi_learn seedumi_core)
seedumi_warnings(seedumi_calibration_types)
