# Export…: the dataset export dialog over ExportBackend (implemented in app/studio).
add_library(seedumi_widgets_export STATIC export_dialog.cpp export_dialog.hpp export_backend.hpp)
set_target_properties(seedumi_widgets_export PROPERTIES AUTOMOC ON)
seedumi_layer(seedumi_widgets_export widgets)
target_link_libraries(seedumi_widgets_export PUBLIC seedumi_core Qt6::Widgets)
seedumi_warnings(seedumi_widgets_export)
