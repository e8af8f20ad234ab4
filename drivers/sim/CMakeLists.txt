# seedumi_drivers_sim: the simulated shared-exoskeleton rig on MuJoCo 2.2.2
# (robot hand, virtual human operator, both exoskeleton units, wrist pose,
# arm). Links core/exo for the encoder model.
file(GLOB sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/tasks/*.cpp)
add_library(seedumi_drivers_sim STATIC ${sim_sources})
seedumi_layer(seedumi_drivers_sim drivers)
target_link_libraries(seedumi_drivers_sim PUBLIC seedumi_drivers seedumi_core PRIVATE mujoco::mujoco)
target_compile_definitions(seedumi_drivers_sim PRIVATE SEEDUMI_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/resources")
seedumi_warnings(seedumi_drivers_sim)

# bench/ is added after drivers/, so the rig benchmark is defined here; its
# source is named rig_bench.cpp so the bench/ glob (bench_*.cpp) skips it.
if(SEEDUMI_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/rig_bench.cpp)
  add_executable(bench_rig ${PROJECT_SOURCE_DIR}/bench/rig_bench.cpp)
  seedumi_layer(bench_rig bench)
  target_link_libraries(bench_rig PRIVATE seedumi_drivers_sim seedumi_drivers seedumi_core)
  seedumi_warnings(bench_rig)
endif()


# The grasp-variety measurement (docs/SIMULATION.md quotes its figures).
if(SEEDUMI_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/grasp_spread_bench.cpp)
  add_executable(bench_grasp_spread ${PROJECT_SOURCE_DIR}/bench/grasp_spread_bench.cpp)
  seedumi_layer(bench_grasp_spread bench)
  target_link_libraries(bench_grasp_spread PRIVATE seedumi_drivers_sim seedumi_drivers seedumi_core)
  seedumi_warnings(bench_grasp_spread)
endif()
