# QtTest on the offscreen platform (no display, no OpenGL). tst_studio_*.cpp exercise the
# studio's app code too; the feature panels' tests live in one folder each.
file(GLOB widget_tests RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/tst_*.cpp)
set(panel_tests)
set(studio_tests)
foreach(file ${widget_tests})
  get_filename_component(name ${file} NAME_WE)
  if(name MATCHES "^tst_studio_")
    list(APPEND studio_tests ${name})
  else()
    list(APPEND panel_tests ${name})
  endif()
endforeach()
seedumi_add_tests(widgets KIND qttest NAMES ${panel_tests} LIBS seedumi_widgets
                  SOURCES widget_test_util.hpp)
seedumi_add_tests(widgets KIND qttest NAMES ${studio_tests} LIBS seedumi_studio_app
                  SOURCES widget_test_util.hpp
                  DEFINITIONS SEEDUMI_STUDIO="$<TARGET_FILE:seedumi-studio>"
                              SEEDUMI_CLI="$<TARGET_FILE:seedumi>"
                  DEPENDS seedumi-studio seedumi)

foreach(feature exo browser review mapping export eval)
  add_subdirectory(${feature})
endforeach()
