#pragma once
// Internal to drivers/calibration: the data plumbing between the sim rig and the learners —
// feature rows, one replay of a demonstration on the robot, D_map and g_φ rows, scoring.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "app/pipelines/calibration/calibration_pipeline.hpp"
#include "core/hand/hand_layout.hpp"
#include "core/learn/mapping_finetune.hpp"
#include "core/learn/mlp_regressor.hpp"
#include "core/mapping/metrics.hpp"
#include "core/mapping/polynomial_baseline.hpp"
#include "drivers/sim/sim_human.hpp"
#include "drivers/sim/sim_objects.hpp"
#include "drivers/sim/sim_robot.hpp"

namespace seedumi::calibration_detail {

using learn::Matrix;
using learn::MlpRegressor;

// e_t ⊕ h_t rows of one encoder trace sampled at 1 kHz.
Matrix features_of(const std::vector<JointVector>& encoders_rad, std::size_t k);
// The history part of a feature row (everything after e_t): g's context h.
Matrix context_of(const Matrix& features);
void append_row(Matrix& m, const float* values, std::size_t count);
void append_joints(Matrix& m, const JointVector& v);

// One grasp demonstration by the sim human.
struct Demo {
  SimObject object = SimObject::FreeSpace;
  std::uint64_t seed = 0;
  std::vector<JointVector> human_rad;
  std::vector<std::uint8_t> human_contact;
};
Demo demonstrate(SimHuman& human, SimObject object, std::uint64_t seed);

// A demonstration and what the robot did replaying it.
struct Replay {
  SimObject object = SimObject::FreeSpace;
  std::vector<JointVector> human_rad;
  std::vector<JointVector> robot_rad;
  std::vector<JointVector> command_rad;
  std::vector<std::uint8_t> contact;  // sim ground truth, either hand touching the object
  Matrix features;                    // human-side e_h ⊕ h_h
};

// Open-loop replay: the commands depend only on the human trace, so they are predicted in one
// batch and then streamed to the robot tick by tick.
void replay_commands(SimRobot& robot, Replay& r, const std::vector<JointVector>& commands,
                     const std::vector<std::uint8_t>& human_contact);
std::vector<JointVector> predict_mlp(const MlpRegressor& f, const Matrix& x);
std::vector<JointVector> predict_poly(const PolynomialBaseline& p,
                                      const std::vector<JointVector>& e);

// g_φ rows of one paired replay: [q_r | h_h] -> e_r, one row in `stride`.
void append_forward_rows(const Replay& r, Matrix& gx, Matrix& gy, std::size_t stride = 1);
// D_map for Eq. 1 from paired[first..]: (e_h ⊕ h_h, h_h, e_h, q_r) per row.
learn::FineTuneData finetune_data(const std::vector<Replay>& paired, std::size_t first);

TrackingMetrics metrics_of(const std::vector<const Replay*>& replays);
// Overall and per object (objects with no replay are left out).
MappingEvaluation score(const std::string& name, const std::vector<Replay>& replays);

// context: PoseContext::Pose gives a joint-local net the first kJointCount inputs as context;
// training says whether fitting may use it (see learn::ContextTraining).
learn::MlpConfig mlp_config(learn::MlpLayout layout, PoseContext context,
                            learn::ContextTraining training, const std::vector<std::size_t>& hidden,
                            std::size_t epochs, std::uint64_t seed);

}  // namespace seedumi::calibration_detail
