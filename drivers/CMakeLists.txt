# seedumi_drivers: every device behind one narrow interface
# (drivers/interfaces/device.hpp). Each driver folder with a CMakeLists.txt
# adds its sources; a folder may build its own library when it needs Qt
# (serial) or vendor SDKs (compiled only when found).
add_library(seedumi_drivers STATIC)
seedumi_layer(seedumi_drivers drivers)
target_link_libraries(seedumi_drivers PUBLIC seedumi_core)
seedumi_warnings(seedumi_drivers)
file(GLOB driver_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${driver_dirs})
  get_filename_component(dir_name ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT dir_name STREQUAL "registry")
    add_subdirectory(${dir})
  endif()
endforeach()
# Last: the registry links every driver family defined above.
add_subdirectory(registry)
