# seedumi_widgets_exo: the 3D hands view (OpenGL, with a QPainter fallback
# where no OpenGL context can be made). The model itself is core/model.
add_library(seedumi_widgets_exo STATIC
  exo_gl_renderer.cpp
  exo_gl_window.cpp
  exo_interaction.cpp
  exo_panel.cpp
  exo_scene.cpp
  exo_sketch_view.cpp
  scene_props.cpp
  orbit_camera.cpp)
set_target_properties(seedumi_widgets_exo PROPERTIES AUTOMOC ON)
seedumi_layer(seedumi_widgets_exo widgets)
target_link_libraries(seedumi_widgets_exo PUBLIC seedumi_core Qt6::Widgets Qt6::OpenGL)
seedumi_warnings(seedumi_widgets_exo)
