# Evaluation: the campaign panel (define, run cell by cell, pause, resume, watch the Table-1
# matrix fill in) over EvalBackend (implemented in app/studio over app/pipelines/eval).
add_library(seedumi_widgets_eval STATIC
  eval_backend.hpp
  eval_matrix.cpp eval_matrix.hpp
  campaign_dialog.cpp campaign_dialog.hpp
  eval_panel.cpp eval_panel.hpp)
set_target_properties(seedumi_widgets_eval PROPERTIES AUTOMOC ON)
seedumi_layer(seedumi_widgets_eval widgets)
target_link_libraries(seedumi_widgets_eval PUBLIC seedumi_core Qt6::Widgets)
seedumi_warnings(seedumi_widgets_eval)
