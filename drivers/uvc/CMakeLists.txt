# UVC cameras through OpenCV's V4L2 backend, and V4L2 device listing.
target_sources(seedumi_drivers PRIVATE uvc_devices.cpp uvc_camera.cpp)
target_link_libraries(seedumi_drivers PRIVATE OpenCV::videoio OpenCV::imgproc OpenCV::core)
