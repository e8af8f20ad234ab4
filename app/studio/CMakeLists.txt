# The studio's controllers over the catalog (the browser's and the Mapping panel's backends): a
# library of their own so widget tests can drive a real catalog without the whole studio.
add_library(seedumi_studio_controllers STATIC catalog_episode_backend.cpp
                                              catalog_mapping_registry.cpp)
seedumi_layer(seedumi_studio_controllers studio)
target_link_libraries(seedumi_studio_controllers PUBLIC seedumi_widgets_browser
                                                        seedumi_widgets_mapping seedumi_core)
seedumi_warnings(seedumi_studio_controllers)

# The studio's app code is a library so tests/widgets can drive it; the executable is main.cpp
# alone. It composes the widgets over the pipelines (paired replay, calibration) and the rig.
add_library(seedumi_studio_app STATIC
  demo_session.cpp
  exo_adapter.cpp
  live_adapters.cpp
  main_window.cpp
  recorder_session.cpp
  replay_launcher.cpp
  studio_app.cpp
  studio_calibration_backend.cpp
  studio_eval_backend.cpp
  studio_operator_gate.cpp
  studio_export_backend.cpp
  studio_options.cpp
  recorder_session_task.cpp
  studio_rig.cpp
  task_scene_props.cpp)
set_target_properties(seedumi_studio_app PROPERTIES AUTOMOC ON)
seedumi_layer(seedumi_studio_app studio)
target_link_libraries(seedumi_studio_app PUBLIC seedumi_studio_controllers seedumi_pipelines
                                                seedumi_widgets_exo seedumi_widgets_browser
                                                seedumi_widgets_review seedumi_widgets_mapping
                                                seedumi_widgets_export seedumi_widgets_eval
                                                seedumi_widgets seedumi_drivers_all
                                                seedumi_drivers seedumi_core Qt6::Widgets)
seedumi_warnings(seedumi_studio_app)

add_executable(seedumi-studio main.cpp)
seedumi_layer(seedumi-studio studio)
target_link_libraries(seedumi-studio PRIVATE seedumi_studio_app)
seedumi_warnings(seedumi-studio)
