# Mapping: the calibration wizard over the stage-by-stage calibration session
# (drivers/calibration), the Mapping panel (active mapping, history, switching
# back, discrepancy of a human episode against its replays) and the mapping
# registry they share.
add_library(seedumi_widgets_mapping STATIC
  calibration_pages.cpp
  calibration_plots.cpp
  calibration_report_page.cpp
  calibration_runner.cpp
  calibration_wizard.cpp
  catalog_mapping_registry.cpp
  mapping_artifact.cpp
  mapping_panel.cpp
  robot_check.cpp)
set_target_properties(seedumi_widgets_mapping PROPERTIES AUTOMOC ON)
target_include_directories(seedumi_widgets_mapping PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(seedumi_widgets_mapping PUBLIC seedumi_widgets seedumi_calibration seedumi_core
                                                     Qt6::Widgets)
seedumi_warnings(seedumi_widgets_mapping)
