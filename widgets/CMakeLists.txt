file(GLOB widget_sources CONFIGURE_DEPENDS *.cpp *.hpp)
if(widget_sources)
  add_library(seedumi_widgets STATIC ${widget_sources})
  set_target_properties(seedumi_widgets PROPERTIES AUTOMOC ON)
  seedumi_layer(seedumi_widgets widgets)
  # OpenCV: the fisheye view undistorts with cv::fisheye (calib3d) and cv::remap. Core: the lens
  # type the view shares with the exporter (core/video/fisheye_lens.hpp).
  target_link_libraries(seedumi_widgets PUBLIC seedumi_core Qt6::Widgets OpenCV::core
                                               OpenCV::imgproc OpenCV::calib3d)
  seedumi_warnings(seedumi_widgets)
endif()

# Feature panels, each its own library in its own folder so one panel's build
# never depends on another's: exo (3D view), browser (episode browser),
# review (timeline, trimming), mapping (mapping panel, calibration wizard), export (dialog),
# eval (evaluation campaigns).
foreach(feature exo browser review mapping export eval)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${feature}/CMakeLists.txt)
    add_subdirectory(${feature})
  endif()
endforeach()
