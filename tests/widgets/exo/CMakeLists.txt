# The 3D hands panel: tst_exo_panel on the offscreen platform (no OpenGL, the software path),
# tst_exo_gl_view under Xvfb (Mesa llvmpipe, the OpenGL path).
seedumi_add_tests(widgets/exo KIND qttest NAMES tst_exo_panel LIBS seedumi_widgets_exo
                  SOURCES exo_test_util.hpp LABEL widgets)
seedumi_add_tests(widgets/exo KIND qttest NAMES tst_exo_gl_view LIBS seedumi_widgets_exo
                  SOURCES exo_test_util.hpp LABEL widgets XVFB)
