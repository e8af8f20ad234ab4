# The 3D hands panel: tst_exo_panel on the offscreen platform (no OpenGL, the
# software path), tst_exo_gl_view under Xvfb (Mesa llvmpipe, the OpenGL path).
foreach(name tst_exo_panel tst_exo_gl_view)
  set(target widgets_exo_${name})
  add_executable(${target} ${name}.cpp exo_test_util.hpp)
  set_target_properties(${target} PROPERTIES AUTOMOC ON)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE seedumi_widgets_exo Qt6::Test)
  target_compile_definitions(${target} PRIVATE SEEDUMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  seedumi_warnings(${target})
endforeach()

add_test(NAME widgets_exo_tst_exo_panel COMMAND widgets_exo_tst_exo_panel)
set_tests_properties(widgets_exo_tst_exo_panel PROPERTIES
  ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
  LABELS widgets
  TIMEOUT 300)

add_test(NAME widgets_exo_tst_exo_gl_view
         COMMAND xvfb-run -a -s "-screen 0 1280x800x24" $<TARGET_FILE:widgets_exo_tst_exo_gl_view>)
set_tests_properties(widgets_exo_tst_exo_gl_view PROPERTIES
  LABELS widgets
  TIMEOUT 300)
