# End-to-end tests that drive the real executables on the synthetic rig.
file(GLOB app_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${app_tests})
  get_filename_component(name ${src} NAME_WE)
  set(target app_${name})
  add_executable(${target} ${src})
  target_link_libraries(${target} PRIVATE seedumi_core nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE SEEDUMI_CLI="$<TARGET_FILE:seedumi>"
                                               SEEDUMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${target} seedumi)
  seedumi_warnings(${target})
  # Serial: the crash test measures loss against wall-clock instants, and a
  # parallel test competing for the two cores would measure the machine instead.
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS app TIMEOUT 900 RUN_SERIAL TRUE)
endforeach()
