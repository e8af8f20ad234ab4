# Mapping: the calibration wizard, the Mapping panel (active mapping, history, switching back,
# discrepancy of a human episode against its replays). They see the pipeline only through
# calibration_backend.hpp and mapping_registry.hpp (implemented in app/studio); they link no
# driver and no pipeline.
add_library(seedumi_widgets_mapping STATIC
  calibration_pages.cpp
  calibration_plots.cpp
  calibration_report_page.cpp
  calibration_report_view.cpp
  calibration_wizard.cpp
  mapping_panel.cpp
  mapping_registry.cpp)
set_target_properties(seedumi_widgets_mapping PROPERTIES AUTOMOC ON)
seedumi_layer(seedumi_widgets_mapping widgets)
target_link_libraries(seedumi_widgets_mapping PUBLIC seedumi_widgets seedumi_calibration_types
                                                     seedumi_core Qt6::Widgets)
seedumi_warnings(seedumi_widgets_mapping)
