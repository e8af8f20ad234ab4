# Review panel tests: QtTest on the offscreen platform, episodes recorded
# through the real recorder into a temporary data root.
add_executable(widgets_tst_review_panel tst_review_panel.cpp)
set_target_properties(widgets_tst_review_panel PROPERTIES AUTOMOC ON)
target_include_directories(widgets_tst_review_panel PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(widgets_tst_review_panel PRIVATE seedumi_widgets_review Qt6::Test)
seedumi_warnings(widgets_tst_review_panel)
add_test(NAME widgets_tst_review_panel COMMAND widgets_tst_review_panel)
set_tests_properties(widgets_tst_review_panel PROPERTIES
  ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
  LABELS widgets
  TIMEOUT 300)

# The docs' screenshot of the review screen (run by hand, not a test).
add_executable(review_screenshot review_screenshot.cpp)
target_include_directories(review_screenshot PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(review_screenshot PRIVATE seedumi_widgets_review seedumi_drivers)
seedumi_warnings(review_screenshot)
