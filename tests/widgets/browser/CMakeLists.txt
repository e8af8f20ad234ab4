# The episode browser against a real catalog in a temporary folder.
if(NOT TARGET seedumi_widgets_browser)
  return()
endif()
foreach(name tst_episode_browser tst_episode_replay)
  set(target widgets_browser_${name})
  add_executable(${target} ${name}.cpp browser_test_catalog.hpp fake_replay_launcher.hpp)
  set_target_properties(${target} PROPERTIES AUTOMOC ON)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE seedumi_widgets_browser Qt6::Test)
  seedumi_warnings(${target})
  add_test(NAME ${target} COMMAND ${target})
  set_tests_properties(${target} PROPERTIES
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
    LABELS widgets
    TIMEOUT 300)
endforeach()

# The dock inside the studio's main window, when the studio's app code is built.
if(TARGET seedumi_studio_app)
  set(target widgets_browser_tst_browser_studio)
  add_executable(${target} tst_browser_studio.cpp browser_test_catalog.hpp)
  set_target_properties(${target} PROPERTIES AUTOMOC ON)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE seedumi_studio_app seedumi_widgets_browser Qt6::Test)
  seedumi_warnings(${target})
  add_test(NAME ${target} COMMAND ${target})
  set_tests_properties(${target} PROPERTIES
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
    LABELS widgets
    TIMEOUT 300)
endif()

# The studio's real paired-replay launcher on the sim robot, built from its own source so the
# test does not depend on the rest of the studio.
if(TARGET seedumi_calibration)
  set(target widgets_browser_tst_studio_replay_launcher)
  add_executable(${target} tst_studio_replay_launcher.cpp
                           ${PROJECT_SOURCE_DIR}/app/studio/replay_launcher.cpp
                           ${PROJECT_SOURCE_DIR}/app/studio/replay_launcher.hpp)
  set_target_properties(${target} PROPERTIES AUTOMOC ON)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE seedumi_calibration seedumi_widgets_browser Qt6::Test)
  seedumi_warnings(${target})
  add_test(NAME ${target} COMMAND ${target})
  set_tests_properties(${target} PROPERTIES
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
    LABELS widgets
    TIMEOUT 300)
endif()
