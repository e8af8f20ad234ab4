#include "drivers/sim/tasks/task_detectors.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/errors.hpp"

namespace seedumi {
namespace {

int require(const mjModel& m, int type, const char* name, const TaskSpec& spec) {
  const int id = mj_name2id(&m, type, name);
  if (id < 0) {
    throw ConfigError(spec.scene.string() + ": the " + spec.name + " task needs '" + name +
                      "' in its scene");
  }
  return id;
}

std::string fmt(const char* format, double a, double b) {
  char text[160];
  std::snprintf(text, sizeof text, format, a, b);
  return text;
}

// Tilt of a body's z axis from the vertical.
double tilt_rad(const mjData& d, int body) {
  return std::acos(std::clamp(d.xmat[9 * body + 8], -1.0, 1.0));
}

class SprayPress final : public SuccessDetector {
 public:
  SprayPress(const TaskSpec& spec, const mjModel& m)
      : can_(require(m, mjOBJ_BODY, "spray_can", spec)),
        geom_(require(m, mjOBJ_GEOM, "spray_can", spec)),
        actuator_qpos_(m.jnt_qposadr[require(m, mjOBJ_JOINT, "spray_actuator", spec)]),
        depth_m_(spec.success("press_depth_m")),
        clear_m_(spec.success("lift_clear_m")),
        max_tilt_rad_(spec.success("max_tilt_rad")),
        hold_s_(spec.success("hold_s")),
        rest_z_m_(m.body_pos[3 * can_ + 2]) {}
  std::string_view name() const override { return "spray_press"; }
  void update(const mjModel& m, const mjData& d, const ContactState& hand) override {
    (void)m;
    (void)geom_;
    const double depth = d.qpos[actuator_qpos_];
    const double lift = d.xpos[3 * can_ + 2] - rest_z_m_;
    // The thumb opposed by two supports: fingers, or the palm the power grasp
    // pulls the can into (the fingertips then only just touch it).
    int supports = hand.palm_in_contact ? 1 : 0;
    for (std::size_t f = 1; f < kFingerCount; ++f) supports += hand.finger_in_contact[f] ? 1 : 0;
    const bool grasped = hand.finger_in_contact[0] && supports >= 2 && lift >= clear_m_ &&
                         tilt_rad(d, can_) <= max_tilt_rad_;
    max_lift_m_ = std::max(max_lift_m_, lift);
    if (grasped) best_depth_m_ = std::max(best_depth_m_, depth);
    if (grasped && depth >= depth_m_) {
      held_s_ += m.opt.timestep;
      if (held_s_ >= hold_s_) pressed_ = true;
    } else {
      held_s_ = 0.0;
    }
  }
  TaskVerdict verdict() const override {
    TaskVerdict v;
    v.outcome = pressed_ ? TaskOutcome::Success : TaskOutcome::Failure;
    v.detector = std::string(name());
    v.metric_name = "press_depth_m";
    v.metric = best_depth_m_;
    v.threshold = depth_m_;
    v.reason = pressed_ ? fmt("pressed %.1f mm while grasped (lifted %.0f mm)", best_depth_m_ * 1e3,
                              max_lift_m_ * 1e3)
                        : fmt("pressed only %.1f mm while grasped (lifted at most %.0f mm)",
                              best_depth_m_ * 1e3, max_lift_m_ * 1e3);
    return v;
  }

 private:
  int can_, geom_, actuator_qpos_;
  double depth_m_, clear_m_, max_tilt_rad_, hold_s_, rest_z_m_;
  double held_s_ = 0.0;
  double best_depth_m_ = 0.0;
  double max_lift_m_ = 0.0;
  bool pressed_ = false;
};

class BallInBasket final : public SuccessDetector {
 public:
  BallInBasket(const TaskSpec& spec, const mjModel& m)
      : ball_(require(m, mjOBJ_BODY, "ball", spec)),
        basket_mocap_(m.body_mocapid[require(m, mjOBJ_BODY, "basket", spec)]),
        radius_m_(m.geom_size[3 * require(m, mjOBJ_GEOM, "ball", spec)]),
        half_m_(spec.success("basket_half_m")),
        height_m_(spec.success("basket_height_m")),
        rest_speed_(spec.success("rest_speed_m_s")) {
    if (basket_mocap_ < 0)
      throw ConfigError(spec.scene.string() + ": 'basket' must be a mocap body");
  }
  std::string_view name() const override { return "ball_in_basket"; }
  void update(const mjModel& m, const mjData& d, const ContactState& hand) override {
    (void)m;
    (void)hand;
    double off = 0.0;
    for (int k = 0; k < 2; ++k)
      off = std::max(off, std::abs(d.xpos[3 * ball_ + k] - d.mocap_pos[3 * basket_mocap_ + k]));
    offset_m_ = off;
    z_m_ = d.xpos[3 * ball_ + 2] - d.mocap_pos[3 * basket_mocap_ + 2];
    // The free joint's linear velocity (world frame) is the first three dofs.
    const int dof = m.jnt_dofadr[m.body_jntadr[ball_]];
    speed_ = std::sqrt(d.qvel[dof] * d.qvel[dof] + d.qvel[dof + 1] * d.qvel[dof + 1] +
                       d.qvel[dof + 2] * d.qvel[dof + 2]);
  }
  TaskVerdict verdict() const override {
    TaskVerdict v;
    const bool inside = offset_m_ <= half_m_ - 0.5 * radius_m_ && z_m_ < height_m_ && z_m_ > 0.0;
    const bool rest = speed_ <= rest_speed_;
    v.outcome = inside && rest ? TaskOutcome::Success : TaskOutcome::Failure;
    v.detector = std::string(name());
    v.metric_name = "offset_from_basket_centre_m";
    v.metric = offset_m_;
    v.threshold = half_m_ - 0.5 * radius_m_;
    if (inside && rest) {
      v.reason = fmt("ball at rest in the basket, %.0f mm from its centre (%.0f mm up)",
                     offset_m_ * 1e3, z_m_ * 1e3);
    } else if (!inside) {
      v.reason = fmt("ball outside the basket: %.0f mm from its centre, %.0f mm up",
                     offset_m_ * 1e3, z_m_ * 1e3);
    } else {
      v.reason =
          fmt("ball in the basket but still moving (%.2f m/s, %.0f mm up)", speed_, z_m_ * 1e3);
    }
    return v;
  }

 private:
  int ball_, basket_mocap_;
  double radius_m_, half_m_, height_m_, rest_speed_;
  double offset_m_ = 1.0, z_m_ = 0.0, speed_ = 0.0;
};

class WipeCoverage final : public SuccessDetector {
 public:
  WipeCoverage(const TaskSpec& spec, const mjModel& m)
      : pad_(require(m, mjOBJ_BODY, "wipe_pad", spec)),
        pad_geom_(require(m, mjOBJ_GEOM, "wipe_pad", spec)),
        table_geom_(require(m, mjOBJ_GEOM, "table", spec)),
        region_mocap_(m.body_mocapid[require(m, mjOBJ_BODY, "wipe_region", spec)]),
        half_x_m_(spec.success("region_half_x_m")),
        half_y_m_(spec.success("region_half_y_m")),
        cell_m_(spec.success("cell_m")),
        coverage_min_(spec.success("coverage_min")),
        min_force_n_(spec.success("min_force_n")) {
    if (region_mocap_ < 0)
      throw ConfigError(spec.scene.string() + ": 'wipe_region' must be a mocap body");
    nx_ = std::max(1, static_cast<int>(std::round(2.0 * half_x_m_ / cell_m_)));
    ny_ = std::max(1, static_cast<int>(std::round(2.0 * half_y_m_ / cell_m_)));
    covered_.assign(static_cast<std::size_t>(nx_ * ny_), 0);
  }
  std::string_view name() const override { return "wipe_coverage"; }
  void update(const mjModel& m, const mjData& d, const ContactState& hand) override {
    (void)hand;
    double force = 0.0;
    for (int i = 0; i < d.ncon; ++i) {
      const mjContact& c = d.contact[i];
      const bool pair = (c.geom1 == pad_geom_ && c.geom2 == table_geom_) ||
                        (c.geom2 == pad_geom_ && c.geom1 == table_geom_);
      if (!pair) continue;
      mjtNum f[6];
      mj_contactForce(&m, &d, i, f);
      force += std::abs(f[0]);
    }
    if (force < min_force_n_) return;
    // The pad's bottom face: its half sizes in its own x, y; cell centres
    // inside that rectangle are wiped.
    const double* size = m.geom_size + 3 * pad_geom_;
    const double* xm = d.geom_xmat + 9 * pad_geom_;
    const double* xp = d.geom_xpos + 3 * pad_geom_;
    const double cx0 = d.mocap_pos[3 * region_mocap_] - half_x_m_;
    const double cy0 = d.mocap_pos[3 * region_mocap_ + 1] - half_y_m_;
    for (int ix = 0; ix < nx_; ++ix) {
      for (int iy = 0; iy < ny_; ++iy) {
        const double px = cx0 + (ix + 0.5) * cell_m_ - xp[0];
        const double py = cy0 + (iy + 0.5) * cell_m_ - xp[1];
        // Into the pad frame (rotation transposed; the table is flat so z is ignored).
        const double lx = xm[0] * px + xm[3] * py;
        const double ly = xm[1] * px + xm[4] * py;
        if (std::abs(lx) <= size[0] && std::abs(ly) <= size[1])
          covered_[static_cast<std::size_t>(ix * ny_ + iy)] = 1;
      }
    }
  }
  double coverage() const {
    std::size_t n = 0;
    for (auto c : covered_) n += c;
    return static_cast<double>(n) / static_cast<double>(covered_.size());
  }
  TaskVerdict verdict() const override {
    TaskVerdict v;
    const double c = coverage();
    v.outcome = c >= coverage_min_ ? TaskOutcome::Success : TaskOutcome::Failure;
    v.detector = std::string(name());
    v.metric_name = "covered_fraction";
    v.metric = c;
    v.threshold = coverage_min_;
    v.reason = fmt("wiped %.0f %% of the region (needs %.0f %%)", c * 100.0, coverage_min_ * 100.0);
    return v;
  }

 private:
  int pad_, pad_geom_, table_geom_, region_mocap_;
  double half_x_m_, half_y_m_, cell_m_, coverage_min_, min_force_n_;
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint8_t> covered_;
};

}  // namespace

std::string_view task_outcome_name(TaskOutcome outcome) {
  return outcome == TaskOutcome::Success ? "success" : "failure";
}

std::unique_ptr<SuccessDetector> make_detector(const TaskSpec& spec, const mjModel& model) {
  switch (spec.kind) {
    case TaskKind::Spray:
      return std::make_unique<SprayPress>(spec, model);
    case TaskKind::Ball:
      return std::make_unique<BallInBasket>(spec, model);
    case TaskKind::Wipe:
      break;
  }
  return std::make_unique<WipeCoverage>(spec, model);
}

}  // namespace seedumi
