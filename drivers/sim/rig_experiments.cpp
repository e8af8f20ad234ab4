#include "drivers/sim/rig_experiments.hpp"

#include <mujoco/mujoco.h>

#include <fstream>

#include "core/errors.hpp"

namespace seedumi {
namespace {

double duration_of(const PairedEpisode& e) {
  return e.steps.empty() ? 0.0 : e.steps.back().t_s;
}

// Steps the robot through the clean command up to the end of the hold.
void hold_pose(SimRobot& robot, SimObject object, std::uint64_t seed) {
  const MotionPlan plan = MotionPlan::grasp(default_intent(object), seed);
  double release = plan.duration_s();
  for (const auto& [t, p] : plan.phases()) {
    if (p == MotionPhase::Release) release = t;
  }
  robot.set_object(object, plan.start_posture());
  for (double t = 0.001; t < release; t += 0.001)
    robot.step(plan.target(t, MotionPlan::Tremor::Off));
}

// Every joint swept over its range: the design reading and both units'.
void write_linkage_csv(const std::filesystem::path& path, const ExoskeletonUnit& human,
                       const ExoskeletonUnit& robot) {
  std::ofstream out(path);
  if (!out) throw IoError(path.string() + ": cannot open for writing");
  out.precision(7);
  out << "joint,q_rad,nominal_rad,human_unit_rad,robot_unit_rad\n";
  const auto& hand = HandLayout::wuji();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto lim = hand.joint(j).limits;
    for (int i = 0; i <= 200; ++i) {
      JointVector q{};
      q[j] = lim.lower_rad + lim.span_rad() * i / 200.0;
      out << hand.joint(j).name << ',' << q[j] << ',' << ExoskeletonUnit::nominal_reading(q)[j]
          << ',' << human.static_reading(q)[j] << ',' << robot.static_reading(q)[j] << '\n';
    }
  }
  out.flush();
  if (!out) throw IoError(path.string() + ": write failed");
}

}  // namespace

RigExperiments run_rig_experiments(const SimRigConfig& config, std::uint64_t seed,
                                   const std::optional<std::filesystem::path>& export_dir) {
  SimHuman human(SimHumanConfig{config.scene, config.human_exo_seed, human_dynamics()});
  SimRobot robot(SimRobotConfig{config.scene, config.robot_exo_seed, robot_dynamics()});
  RigExperiments out;
  std::vector<SimObject> objects{SimObject::FreeSpace};
  objects.insert(objects.end(), kCalibrationObjects.begin(), kCalibrationObjects.end());
  for (SimObject o : objects) {
    // Free space: the spherical grasp closing on nothing.
    const PairedEpisode episode = paired_replay(human, robot, default_intent(o), o, seed);
    out.simulated_s += 2.0 * duration_of(episode);
    RigSummaryRow row{discrepancy(episode), command_deflection(robot, o, 1.0, seed)};
    out.simulated_s += row.deflection.simulated_s;
    out.rows.push_back(row);
    if (export_dir)
      write_paired_csv(*export_dir / ("paired_" + std::string(object_name(o)) + ".csv"), episode);
  }
  for (SimObject o : kCalibrationObjects) {
    for (double squeeze : kLoadSweepSqueeze) {
      out.load_sweep.push_back(command_deflection(robot, o, squeeze, seed));
      out.simulated_s += out.load_sweep.back().simulated_s;
    }
  }
  if (export_dir) {
    write_summary_csv(*export_dir / "summary.csv", out.rows);
    write_load_csv(*export_dir / "load.csv", out.load_sweep);
    write_linkage_csv(*export_dir / "linkage.csv", human.exo(), robot.exo());
    for (SimObject o : kCalibrationObjects) {
      hold_pose(robot, o, seed);
      write_geometry_csv(*export_dir / ("grasp_" + std::string(object_name(o)) + ".csv"),
                         robot.hand());
    }
  }
  return out;
}

void write_geometry_csv(const std::filesystem::path& path, const HandSim& hand) {
  const mjModel& m = hand.model();
  const mjData& d = hand.data();
  std::ofstream out(path);
  if (!out) throw IoError(path.string() + ": cannot open for writing");
  out.precision(6);
  out << "name,type,x,y,z,r0,r1,r2,r3,r4,r5,r6,r7,r8,size0,size1,size2,group,in_contact\n";
  const int selected = hand.index().object_geom(hand.object());
  for (int g = 0; g < m.ngeom; ++g) {
    const bool object = m.geom_group[g] == 0;
    if (object && g != selected) continue;  // only the object in use, no table or other objects
    if (m.geom_group[g] == 2) continue;     // the exo layer is drawn in the 3D view, not here
    const char* name = mj_id2name(&m, mjOBJ_GEOM, g);
    bool touching = false;
    for (int c = 0; c < d.ncon; ++c)
      touching = touching || d.contact[c].geom1 == g || d.contact[c].geom2 == g;
    out << (name ? name : "") << ',' << m.geom_type[g];
    for (int k = 0; k < 3; ++k) out << ',' << d.geom_xpos[3 * g + k];
    for (int k = 0; k < 9; ++k) out << ',' << d.geom_xmat[9 * g + k];
    for (int k = 0; k < 3; ++k) out << ',' << m.geom_size[3 * g + k];
    out << ',' << m.geom_group[g] << ',' << int(touching) << '\n';
  }
  out.flush();
  if (!out) throw IoError(path.string() + ": write failed");
}

}  // namespace seedumi
