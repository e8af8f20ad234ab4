# The episode browser: the catalog as a filterable, sortable table with the
# label / note / bin actions and the paired-replay launcher's progress.
add_library(seedumi_widgets_browser STATIC
  catalog_episode_backend.cpp
  catalog_episode_backend.hpp
  episode_backend.hpp
  episode_browser.cpp
  episode_browser.hpp
  episode_filter_proxy.cpp
  episode_filter_proxy.hpp
  episode_table_model.cpp
  episode_table_model.hpp
  episode_table_view.cpp
  episode_table_view.hpp)
set_target_properties(seedumi_widgets_browser PROPERTIES AUTOMOC ON)
target_include_directories(seedumi_widgets_browser PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(seedumi_widgets_browser PUBLIC seedumi_core Qt6::Widgets)
seedumi_warnings(seedumi_widgets_browser)
