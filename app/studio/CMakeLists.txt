# The studio's app code is a library so tests/widgets can drive it; the
# executable is main.cpp alone.
add_library(seedumi_studio_app STATIC
  demo_session.cpp
  live_adapters.cpp
  main_window.cpp
  recorder_session.cpp
  studio_app.cpp
  studio_options.cpp
  studio_rig.cpp)
set_target_properties(seedumi_studio_app PROPERTIES AUTOMOC ON)
target_include_directories(seedumi_studio_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(seedumi_studio_app PUBLIC seedumi_widgets seedumi_drivers_all seedumi_drivers seedumi_core
                                         Qt6::Widgets)
seedumi_warnings(seedumi_studio_app)
# Feature panels (widgets/<feature>/) the main window composes when built.
foreach(feature exo browser review mapping)
  if(TARGET seedumi_widgets_${feature})
    target_link_libraries(seedumi_studio_app PUBLIC seedumi_widgets_${feature})
    target_compile_definitions(seedumi_studio_app PUBLIC SEEDUMI_HAVE_WIDGETS_${feature})
  endif()
endforeach()

# The 3D hands panel's hub adapter, only with that panel.
if(TARGET seedumi_widgets_exo)
  target_sources(seedumi_studio_app PRIVATE exo_adapter.cpp)
endif()

add_executable(seedumi-studio main.cpp)
target_link_libraries(seedumi-studio PRIVATE seedumi_studio_app)
seedumi_warnings(seedumi-studio)

# Paired replay from the episode browser (replay_launcher.cpp). It links libtorch through
# seedumi_calibration, so only where that library is built.
if(TARGET seedumi_calibration)
  target_sources(seedumi_studio_app PRIVATE replay_launcher.cpp)
  target_link_libraries(seedumi_studio_app PUBLIC seedumi_calibration)
  target_compile_definitions(seedumi_studio_app PUBLIC SEEDUMI_HAVE_PAIRED_REPLAY)
endif()
