# Episode review: timeline, playback, trimming (undo stack -> catalog), replay
# overlay and discrepancy plot. Qt-free parts live in core/review.
add_library(seedumi_widgets_review STATIC
  discrepancy_plot.cpp
  review_commands.cpp
  review_panel.cpp
  review_panel_edit.cpp
  review_timeline.cpp
  review_trace_source.cpp)
set_target_properties(seedumi_widgets_review PROPERTIES AUTOMOC ON)
seedumi_layer(seedumi_widgets_review widgets)
target_link_libraries(seedumi_widgets_review PUBLIC seedumi_widgets seedumi_core Qt6::Widgets)
seedumi_warnings(seedumi_widgets_review)
