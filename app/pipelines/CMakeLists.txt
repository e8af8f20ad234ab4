# seedumi_pipelines: the jobs that orchestrate devices, the catalog, the recorder and the
# learners (docs/ARCHITECTURE.md). Qt-free; both executables run them through this one
# library, and tests/app/pipelines runs them headless. One folder per pipeline.
add_library(seedumi_pipelines STATIC
  # Calibration (paper §4, M.1 + M.2): stage by stage over the catalog (catalog_*), sequenced
  # by one pipeline (catalog_calibration), one artifact writer (mapping_store).
  calibration/calibration_data.cpp
  calibration/calibration_study.cpp
  calibration/calibration_study_charts.cpp
  calibration/catalog_babbling.cpp
  calibration/catalog_calibration.cpp
  calibration/catalog_demos.cpp
  calibration/catalog_evaluate.cpp
  calibration/catalog_fit.cpp
  calibration/catalog_recording.cpp
  calibration/mapping_store.cpp
  calibration/paired_dataset.cpp
  calibration/paired_replay_catalog.cpp
  calibration/sim_robot_check.cpp
  # Dataset export (M.3): catalog episodes -> LeRobot, ACT, robomimic or zarr.
  export/dataset_append.cpp
  export/dataset_export.cpp
  export/export_sinks.cpp
  # Teleoperation (condition T): exoskeleton -> learned mapping -> guard -> hand, measured.
  teleop/teleop_loop.cpp
  teleop/teleop_mapper.cpp
  teleop/teleop_runner.cpp
  # Task demonstrations on the sim rig, in lockstep with the fisheye (issue 12).
  collect/collect_task.cpp
  collect/collect_teleop.cpp
  # Policy rollouts on the sim robot hand (issue 13).
  rollout/dataset_contract.cpp
  rollout/live_rollout.cpp
  rollout/policy_factory.cpp
  rollout/replay_commands.cpp
  rollout/rollout_common.cpp
  rollout/rollout_scene.cpp
  rollout/sim_rollout.cpp
  rollout/task_record.cpp
  # Evaluation campaigns over the rollouts, and the report's pictures (issue 13).
  eval/eval_charts.cpp
  eval/eval_run.cpp
  eval/operator_run.cpp)
seedumi_layer(seedumi_pipelines pipelines)
target_link_libraries(seedumi_pipelines PUBLIC seedumi_calibration_types seedumi_drivers_sim
                                               seedumi_drivers_sim_camera seedumi_drivers_policy
                                               seedumi_drivers seedumi_learn seedumi_core
                                        # The report's pictures; the ACT export's JPEG frames.
                                        PRIVATE OpenCV::imgproc OpenCV::imgcodecs)
seedumi_warnings(seedumi_pipelines)
