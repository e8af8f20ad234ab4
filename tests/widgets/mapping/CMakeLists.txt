# The calibration wizard end to end on the sim rig at tiny scale, and the
# Mapping panel over the catalog registry in a temporary data root.
if(NOT TARGET seedumi_widgets_mapping)
  return()
endif()
foreach(name tst_mapping_panel tst_wizard_accept tst_wizard_cancel_reject tst_catalog_mapping_registry)
  set(target widgets_mapping_${name})
  add_executable(${target} ${name}.cpp wizard_test_util.hpp)
  set_target_properties(${target} PROPERTIES AUTOMOC ON)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE seedumi_widgets_mapping Qt6::Test)
  target_compile_definitions(${target} PRIVATE SEEDUMI_BINARY_DIR="${PROJECT_BINARY_DIR}"
                                               SEEDUMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  seedumi_warnings(${target})
  add_test(NAME ${target} COMMAND ${target})
  set_tests_properties(${target} PROPERTIES
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
    LABELS widgets
    TIMEOUT 300)
endforeach()
