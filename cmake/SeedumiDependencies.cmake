# Third-party packages beyond the recording core, with the workarounds
# platform-notes.md lists for Debian 12.

# OpenCV: the per-module Debian packages ship no CMake config and no .pc file
# (only the libopencv-dev metapackage does, with ~300 MB of VTK and MPI), so
# imported targets are made by hand for the modules we use.
set(SEEDUMI_OPENCV_INCLUDE_DIR /usr/include/opencv4)
foreach(module core imgproc calib3d videoio imgcodecs)
  find_library(SEEDUMI_OPENCV_${module}_LIB opencv_${module} REQUIRED)
  if(NOT TARGET OpenCV::${module})
    add_library(OpenCV::${module} SHARED IMPORTED)
    set_target_properties(OpenCV::${module} PROPERTIES
      IMPORTED_LOCATION ${SEEDUMI_OPENCV_${module}_LIB}
      INTERFACE_INCLUDE_DIRECTORIES ${SEEDUMI_OPENCV_INCLUDE_DIR})
  endif()
endforeach()

# MuJoCo 2.2.2: its exported target names /usr/include/libqhull_r/, which may
# not exist; drop missing include folders instead of failing at generate time.
find_package(mujoco REQUIRED)
get_target_property(_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(_mujoco_existing)
foreach(dir ${_mujoco_includes})
  if(EXISTS ${dir})
    list(APPEND _mujoco_existing ${dir})
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mujoco_existing}")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Qt6 REQUIRED COMPONENTS SerialPort Network OpenGL OpenGLWidgets)

# The 3D hand view's model: URDF parsing (urdfdom) and link meshes (assimp).
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
