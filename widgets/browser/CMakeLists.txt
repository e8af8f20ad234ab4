# The episode browser: the catalog as a filterable, sortable table with the
# label / note / bin actions and the paired-replay launcher's progress.
add_library(seedumi_widgets_browser STATIC
  episode_backend.hpp
  episode_browser.cpp
  episode_browser.hpp
  episode_exports_line.cpp
  episode_exports_line.hpp
  episode_filter_proxy.cpp
  episode_filter_proxy.hpp
  episode_table_model.cpp
  episode_table_model.hpp
  episode_table_view.cpp
  episode_table_view.hpp)
set_target_properties(seedumi_widgets_browser PROPERTIES AUTOMOC ON)
seedumi_layer(seedumi_widgets_browser widgets)
target_link_libraries(seedumi_widgets_browser PUBLIC seedumi_core Qt6::Widgets)
seedumi_warnings(seedumi_widgets_browser)
