# app/: the pipelines both executables run, then the command-line tool and the studio.
add_subdirectory(pipelines)
foreach(dir cli studio)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
