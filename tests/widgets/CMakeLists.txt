# One QtTest executable per tst_*.cpp, run on the offscreen platform (no
# display, no OpenGL). tst_studio_*.cpp exercise the studio's app code too.
file(GLOB widget_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tst_*.cpp)
foreach(src ${widget_tests})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "^tst_studio_" AND NOT TARGET seedumi_studio_app)
    continue()
  endif()
  set(target widgets_${name})
  add_executable(${target} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/widget_test_util.hpp)
  set_target_properties(${target} PROPERTIES AUTOMOC ON)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE seedumi_widgets Qt6::Test)
  if(name MATCHES "^tst_studio_")
    target_link_libraries(${target} PRIVATE seedumi_studio_app)
    target_compile_definitions(${target} PRIVATE SEEDUMI_STUDIO="$<TARGET_FILE:seedumi-studio>")
    add_dependencies(${target} seedumi-studio)
  endif()
  target_compile_definitions(${target} PRIVATE
    SEEDUMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SEEDUMI_BINARY_DIR="${PROJECT_BINARY_DIR}")
  seedumi_warnings(${target})
  add_test(NAME ${target} COMMAND ${target})
  set_tests_properties(${target} PROPERTIES
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
    LABELS widgets
    TIMEOUT 300)
endforeach()

# Tests of the feature panels (widgets/<feature>/), one folder each.
foreach(feature exo browser review mapping)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${feature}/CMakeLists.txt)
    add_subdirectory(${feature})
  endif()
endforeach()
