# Review panel tests: QtTest on the offscreen platform, episodes recorded through the real
# recorder into a temporary data root.
seedumi_add_tests(widgets/review KIND qttest NAMES tst_review_panel LIBS seedumi_widgets_review
                  PREFIX widgets LABEL widgets)

# The docs' screenshot of the review screen (run by hand, not a test).
add_executable(review_screenshot review_screenshot.cpp)
seedumi_layer(review_screenshot tests)
target_link_libraries(review_screenshot PRIVATE seedumi_widgets_review seedumi_drivers)
seedumi_warnings(review_screenshot)
