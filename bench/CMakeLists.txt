file(GLOB bench_sources CONFIGURE_DEPENDS bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  seedumi_layer(${name} bench)
  target_link_libraries(${name} PRIVATE seedumi_drivers seedumi_core)
  seedumi_warnings(${name})
endforeach()

# bench_trace_redraw times TraceView against QCustomPlot: it needs the widgets
# and QCustomPlot's Qt 6 build (libqcustomplot2.1-qt6; platform-notes.md: Qt
# PrintSupport must be found first).
if(TARGET bench_trace_redraw)
  find_package(Qt6 COMPONENTS Widgets PrintSupport)
  find_package(QCustomPlotQt6 QUIET)
  if(TARGET QCustomPlotQt6::QCustomPlotQt6 AND TARGET seedumi_widgets)
    target_link_libraries(bench_trace_redraw PRIVATE seedumi_widgets QCustomPlotQt6::QCustomPlotQt6)
  else()
    message(STATUS "bench_trace_redraw: QCustomPlotQt6 not found, the benchmark is left out")
    set_target_properties(bench_trace_redraw PROPERTIES EXCLUDE_FROM_ALL ON)
  endif()
endif()

# The 3D hands view (Qt, OpenGL): its own block, the glob above is core-only.
if(TARGET seedumi_widgets_exo)
  add_executable(bench_exo_view exo_view_bench.cpp)
  target_link_libraries(bench_exo_view PRIVATE seedumi_widgets_exo seedumi_core)
  target_compile_definitions(bench_exo_view PRIVATE SEEDUMI_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources")
  seedumi_warnings(bench_exo_view)
endif()

# The episode browser's refresh cost (needs Qt: its own block, not the glob's link line).
if(TARGET seedumi_widgets_browser)
  target_link_libraries(bench_browser_refresh PRIVATE seedumi_studio_controllers)
endif()

# The review panel's open as the reviewer sees it (Qt: its own block).
if(TARGET seedumi_widgets_review)
  add_executable(bench_review_panel review_panel_bench.cpp)
  target_link_libraries(bench_review_panel PRIVATE seedumi_widgets_review seedumi_core)
  seedumi_warnings(bench_review_panel)
endif()

# Dataset export speed and peak RSS per format (the export pipeline: its own block, the glob
# above links only core and drivers).
add_executable(bench_export export_bench.cpp)
seedumi_layer(bench_export bench)
target_link_libraries(bench_export PRIVATE seedumi_pipelines seedumi_core)
seedumi_warnings(bench_export)

# Teleoperation latency on the live sim rig (the teleop pipeline: its own block, like export).
add_executable(bench_teleop teleop_bench.cpp)
seedumi_layer(bench_teleop bench)
target_link_libraries(bench_teleop PRIVATE seedumi_pipelines seedumi_core)
seedumi_warnings(bench_teleop)

# The openpi policy client's per-step overhead against the local Python server (drivers/policy).
add_executable(bench_policy policy_bench.cpp)
seedumi_layer(bench_policy bench)
target_link_libraries(bench_policy PRIVATE seedumi_drivers_policy seedumi_core)
target_compile_definitions(bench_policy PRIVATE SEEDUMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
seedumi_warnings(bench_policy)
