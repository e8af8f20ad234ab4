# seedumi_drivers_sim_camera: the rig's simulated 150 degree fisheye camera
# (MuJoCo offscreen render + KB4 remap). OpenGL comes from EGL (headless) or
# GLX (an X server); without either the camera still builds and sends its
# degraded frames.
find_library(SEEDUMI_EGL_LIB EGL)
find_library(SEEDUMI_OPENGL_LIB OpenGL)
find_library(SEEDUMI_GLX_LIB GLX)
find_library(SEEDUMI_X11_LIB X11)
find_path(SEEDUMI_EGL_INCLUDE EGL/egl.h)
find_path(SEEDUMI_GLX_INCLUDE GL/glx.h)

add_library(seedumi_drivers_sim_camera STATIC
  degraded_frame.cpp
  fisheye_layout.cpp
  fisheye_renderer.cpp
  gl_context.cpp
  mujoco_support.cpp
  pose_snapshot.cpp
  sim_fisheye_camera.cpp)
target_link_libraries(seedumi_drivers_sim_camera
  PUBLIC seedumi_drivers seedumi_core mujoco::mujoco OpenCV::core OpenCV::imgproc OpenCV::calib3d
         Threads::Threads)
seedumi_layer(seedumi_drivers_sim_camera drivers)
seedumi_warnings(seedumi_drivers_sim_camera)

if(SEEDUMI_EGL_LIB AND SEEDUMI_EGL_INCLUDE)
  target_sources(seedumi_drivers_sim_camera PRIVATE gl_context_egl.cpp)
  target_compile_definitions(seedumi_drivers_sim_camera PRIVATE SEEDUMI_HAVE_EGL=1)
  target_link_libraries(seedumi_drivers_sim_camera PRIVATE ${SEEDUMI_EGL_LIB})
else()
  message(STATUS "sim camera: libEGL not found, no headless OpenGL (degraded frames only)")
endif()
if(SEEDUMI_GLX_LIB AND SEEDUMI_OPENGL_LIB AND SEEDUMI_X11_LIB AND SEEDUMI_GLX_INCLUDE)
  target_sources(seedumi_drivers_sim_camera PRIVATE gl_context_glx.cpp)
  target_compile_definitions(seedumi_drivers_sim_camera PRIVATE SEEDUMI_HAVE_GLX=1)
  target_link_libraries(seedumi_drivers_sim_camera
    PRIVATE ${SEEDUMI_GLX_LIB} ${SEEDUMI_OPENGL_LIB} ${SEEDUMI_X11_LIB})
else()
  message(STATUS "sim camera: libGLX/libOpenGL/libX11 not found, no GLX fallback")
endif()

if(SEEDUMI_BUILD_BENCH)
  add_executable(camera_bench ${PROJECT_SOURCE_DIR}/bench/camera_bench.cpp)
  seedumi_layer(camera_bench bench)
  target_link_libraries(camera_bench PRIVATE seedumi_drivers_sim_camera OpenCV::imgcodecs)
  target_compile_definitions(camera_bench PRIVATE SEEDUMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The live rig (drivers/sim, added before this folder) for --sim-rig.
  if(TARGET seedumi_drivers_sim)
    target_link_libraries(camera_bench PRIVATE seedumi_drivers_sim)
    target_compile_definitions(camera_bench PRIVATE SEEDUMI_HAVE_SIM_RIG=1)
  endif()
  seedumi_warnings(camera_bench)
endif()
