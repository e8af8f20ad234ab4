# seedumi_drivers_all: one place that knows every driver family, so the
# studio and the CLI build rigs from the same registry.
add_library(seedumi_drivers_all STATIC all_drivers.cpp external_drive.cpp live_rig.cpp)
if(TARGET seedumi_drivers_sim_camera)
  target_sources(seedumi_drivers_all PRIVATE sim_camera_driver.cpp)
endif()
seedumi_layer(seedumi_drivers_all drivers)
target_link_libraries(seedumi_drivers_all PUBLIC seedumi_drivers_sim seedumi_drivers_serial
                                                 seedumi_drivers seedumi_core)
if(TARGET seedumi_drivers_sim_camera)
  target_link_libraries(seedumi_drivers_all PUBLIC seedumi_drivers_sim_camera)
  target_compile_definitions(seedumi_drivers_all PRIVATE SEEDUMI_HAVE_SIM_CAMERA=1)
endif()
seedumi_warnings(seedumi_drivers_all)
