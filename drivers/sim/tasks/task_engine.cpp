#include "drivers/sim/tasks/task_engine.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"

namespace seedumi {
namespace {

constexpr double kTickS = 0.001;
constexpr std::uint64_t kPoseEveryTicks = 5;  // the T265's 200 Hz

double min_jerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

std::array<double, 4> yaw_quat(double yaw_rad) {
  return {std::cos(yaw_rad / 2.0), 0.0, 0.0, std::sin(yaw_rad / 2.0)};
}

std::array<double, 3> rotate(const std::array<double, 4>& q, const std::array<double, 3>& v) {
  const std::array<double, 4> p{0.0, v[0], v[1], v[2]};
  const std::array<double, 4> qc{q[0], -q[1], -q[2], -q[3]};
  const auto r = quat_multiply(quat_multiply(q, p), qc);
  return {r[1], r[2], r[3]};
}

WristPose shifted(WristPose p, double dx, double dy, double dz) {
  p.position_m[0] += dx;
  p.position_m[1] += dy;
  p.position_m[2] += dz;
  return p;
}

// The bodies a task's hand contacts count on: the grasped body and everything it carries.
std::vector<int> body_and_children(const mjModel& m, int root) {
  std::vector<int> out;
  for (int b = 0; b < m.nbody; ++b) {
    for (int a = b; a > 0; a = m.body_parentid[a]) {
      if (a == root) {
        out.push_back(b);
        break;
      }
    }
  }
  return out;
}

// The spray operator's hand shapes. The thumb's are closure targets from the
// grasp's contact posture: open by `thumb_open` closures on the way in (so it
// clears the button's edge), `thumb_hold` closures while holding (resting on
// the button) and `press` closures past that for the press, so the press draw
// sets the thumb's force on the button instead of driving an already
// saturated servo on. The fingers hold at `squeeze` throughout.
struct SprayPostures {
  JointVector open, wrapped, closed, pressed;
};

SprayPostures spray_postures(const TaskGrasp& grasp, double squeeze, double thumb_hold,
                             double press, double thumb_open) {
  SprayPostures q;
  q.open = task_preshape(grasp);
  q.closed = task_closed(grasp, squeeze);
  q.pressed = q.closed;
  for (std::size_t j = 0; j < kJointsPerFinger; ++j) {
    const std::size_t i = HandLayout::index(Finger::Thumb, j);
    q.open[i] = grasp.contact_rad[i] - thumb_open * grasp.closure_rad[i];
    q.closed[i] = grasp.contact_rad[i] + thumb_hold * grasp.closure_rad[i];
    q.pressed[i] = grasp.contact_rad[i] + (thumb_hold + press) * grasp.closure_rad[i];
  }
  q.wrapped = q.closed;
  for (std::size_t j = 0; j < kJointsPerFinger; ++j) {
    const std::size_t i = HandLayout::index(Finger::Thumb, j);
    q.wrapped[i] = q.open[i];
  }
  const HandLayout& layout = HandLayout::wuji();
  q.open = layout.clamp(q.open);
  q.wrapped = layout.clamp(q.wrapped);
  q.closed = layout.clamp(q.closed);
  q.pressed = layout.clamp(q.pressed);
  return q;
}

}  // namespace

std::vector<TaskStartPose> draw_start_poses(const TaskSpec& spec, const mjModel& m,
                                            std::uint64_t seed) {
  // Its own stream, so the operator's draws never shift the poses.
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<TaskStartPose> out;
  for (const BodyRange& r : spec.randomise) {
    const int body = mj_name2id(&m, mjOBJ_BODY, r.body.c_str());
    if (body < 0)
      throw ConfigError(spec.file.string() + ": randomised body '" + r.body + "' is not in " +
                        spec.scene.string());
    TaskStartPose p;
    p.body = r.body;
    p.position_m = {r.center_m[0] + r.half_range_m[0] * unit(rng),
                    r.center_m[1] + r.half_range_m[1] * unit(rng), m.body_pos[3 * body + 2]};
    p.yaw_rad = r.yaw_half_range_rad * unit(rng);
    out.push_back(p);
  }
  return out;
}

TaskEngine::TaskEngine(TaskSpec spec, std::uint64_t seed, std::uint64_t exo_seed)
    : spec_(std::move(spec)),
      seed_(seed),
      human_(std::make_unique<SimHuman>(SimHumanConfig{spec_.scene, exo_seed, human_dynamics()})),
      t265_(seed),
      rng_(seed * 1000003ull + 5) {
  grasp_ = task_grasp(spec_);
  const mjModel& m = human_->hand().model();
  const int grasped = mj_name2id(&m, mjOBJ_BODY, spec_.grasp_body.c_str());
  if (grasped < 0)
    throw ConfigError(spec_.file.string() + ": grasp body '" + spec_.grasp_body + "' is not in " +
                      spec_.scene.string());
  human_->hand().set_contact_bodies(body_and_children(m, grasped));
  detector_ = make_detector(spec_, m);
  start_ = draw_start_poses(spec_, m, seed_);
  place_bodies();
  build_script();
  wrist_ = wrist_at(0.0);
  human_->hand().set_mount_pose(wrist_);
  human_->set_object(SimObject::FreeSpace, relaxed_posture());
  place_bodies();  // set_object resets the data
  human_->hand().set_mount_pose(wrist_);
  human_->hand().place_hand_at_mount();
  mj_forward(&human_->hand().model(), &human_->hand().mutable_data());
  total_ticks_ = static_cast<std::uint64_t>(std::llround(spec_.duration_s * 1000.0));
}

TaskEngine::~TaskEngine() = default;

void TaskEngine::place_bodies() {
  const mjModel& m = human_->hand().model();
  mjData& d = human_->hand().mutable_data();
  for (const TaskStartPose& p : start_) {
    const int body = mj_name2id(&m, mjOBJ_BODY, p.body.c_str());
    const auto q = yaw_quat(p.yaw_rad);
    const int mocap = m.body_mocapid[body];
    if (mocap >= 0) {
      for (int k = 0; k < 3; ++k)
        d.mocap_pos[3 * mocap + k] = p.position_m[static_cast<std::size_t>(k)];
      for (int k = 0; k < 4; ++k) d.mocap_quat[4 * mocap + k] = q[static_cast<std::size_t>(k)];
      continue;
    }
    const int joint = m.body_jntadr[body];
    if (joint < 0 || m.jnt_type[joint] != mjJNT_FREE)
      throw ConfigError(spec_.scene.string() + ": randomised body '" + p.body +
                        "' is neither a free body nor a mocap body");
    double* qpos = d.qpos + m.jnt_qposadr[joint];
    for (int k = 0; k < 3; ++k) qpos[k] = p.position_m[static_cast<std::size_t>(k)];
    for (int k = 0; k < 4; ++k) qpos[3 + k] = q[static_cast<std::size_t>(k)];
    double* qvel = d.qvel + m.jnt_dofadr[joint];
    for (int k = 0; k < 6; ++k) qvel[k] = 0.0;
  }
  // A scene may hold the grasped body on a rest (<body>_tee, a mocap ring the
  // ball waits on): it goes under the body's drawn start.
  const int tee = mj_name2id(&m, mjOBJ_BODY, (spec_.grasp_body + "_tee").c_str());
  const TaskStartPose* held = start_of(spec_.grasp_body);
  if (tee >= 0 && held && m.body_mocapid[tee] >= 0) {
    const int mocap = m.body_mocapid[tee];
    d.mocap_pos[3 * mocap] = held->position_m[0];
    d.mocap_pos[3 * mocap + 1] = held->position_m[1];
  }
}

const TaskStartPose* TaskEngine::start_of(const std::string& body) const {
  for (const auto& p : start_) {
    if (p.body == body) return &p;
  }
  return nullptr;
}

double TaskEngine::draw_normal(const std::string& name, double mean, double sd, double lo,
                               double hi) {
  std::normal_distribution<double> n(0.0, 1.0);
  const double v = std::clamp(mean + sd * n(rng_), lo, hi);
  draws_[name] = v;
  return v;
}

double TaskEngine::jittered(double duration_s) {
  std::normal_distribution<double> n(0.0, 1.0);
  return duration_s * std::clamp(1.0 + spec_.op("timing_jitter") * n(rng_), 0.6, 1.5);
}

void TaskEngine::build_script() {
  // The operator sees the object where it is and aims the palm there, with
  // a small error of aim (position and yaw) drawn per demo.
  const TaskStartPose* object = start_of(spec_.grasp_body);
  const mjModel& m = human_->hand().model();
  const int body = mj_name2id(&m, mjOBJ_BODY, spec_.grasp_body.c_str());
  std::array<double, 3> at{m.body_pos[3 * body], m.body_pos[3 * body + 1],
                           m.body_pos[3 * body + 2]};
  double yaw = 0.0;
  if (object) {
    at = object->position_m;
    yaw = object->yaw_rad;
  }
  const double sd = spec_.op("approach_sd_m");
  const double ex = draw_normal("aim_error_x_m", 0.0, sd, -3 * sd, 3 * sd);
  const double ey = draw_normal("aim_error_y_m", 0.0, sd, -3 * sd, 3 * sd);
  const double ez = draw_normal("aim_error_z_m", 0.0, sd * 0.5, -1.5 * sd, 1.5 * sd);
  double yaw_error = 0.0;
  if (spec_.operator_params.count("yaw_sd_rad")) {
    const double ys = spec_.op("yaw_sd_rad");
    yaw_error = draw_normal("aim_error_yaw_rad", 0.0, ys, -3 * ys, 3 * ys);
  }
  const auto q_yaw = yaw_quat(yaw + yaw_error);
  const auto offset = rotate(q_yaw, spec_.palm_offset_m);
  WristPose grasp;
  for (std::size_t k = 0; k < 3; ++k) grasp.position_m[k] = at[k] + offset[k];
  grasp = shifted(grasp, ex, ey, ez);
  grasp.orientation_wxyz = quat_multiply(q_yaw, spec_.palm_quat_wxyz);
  // Back from the grasp along the back of the hand (+z of the palm frame).
  const auto back = rotate(grasp.orientation_wxyz, {0.0, 0.0, 1.0});
  const WristPose hover = shifted(grasp, back[0] * spec_.approach_m, back[1] * spec_.approach_m,
                                  back[2] * spec_.approach_m);
  switch (spec_.kind) {
    case TaskKind::Spray:
      script_spray(grasp, hover);
      break;
    case TaskKind::Ball:
      script_ball(grasp, hover);
      break;
    case TaskKind::Wipe:
      script_wipe(grasp, hover);
      break;
  }
}

double TaskEngine::script_approach(const WristPose& grasp, const WristPose& hover,
                                   const JointVector& open) {
  double t = 0.0;
  wrist_keys_ = {{0.0, hover}};
  finger_keys_ = {{0.0, relaxed_posture()}};
  actions_ = {{0.0, MotionPhase::Approach, "preshape"}};
  t += jittered(0.4);
  finger_keys_.push_back({t, open});
  wrist_keys_.push_back({t, hover});
  actions_.push_back({t, MotionPhase::Approach, "approach"});
  t += jittered(0.9);
  wrist_keys_.push_back({t, grasp});
  finger_keys_.push_back({t, open});
  actions_.push_back({t, MotionPhase::Close, "grasp"});
  return t;
}

void TaskEngine::script_spray(const WristPose& grasp, const WristPose& hover) {
  const double squeeze =
      draw_normal("squeeze", spec_.op("squeeze_mean"), spec_.op("squeeze_sd"), 0.2, 2.0);
  const double press = draw_normal("press", spec_.op("press_mean"), spec_.op("press_sd"), 0.0, 2.5);
  const SprayPostures q = spray_postures(grasp_, squeeze, squeeze * spec_.op("thumb_hold"), press,
                                         spec_.op("thumb_open"));
  const WristPose lifted = shifted(grasp, 0, 0, spec_.op("lift_m"));
  double t = script_approach(grasp, hover, q.open);
  // The fingers wrap the can first and the thumb comes onto the button after
  // them: closing all together, the thumb reached the button while the can
  // still stood free and shoved it in before the fingers held the can.
  t += jittered(0.6);
  finger_keys_.push_back({t, q.wrapped});
  wrist_keys_.push_back({t, grasp});
  actions_.push_back({t, MotionPhase::Close, "thumb on button"});
  t += jittered(0.5);
  finger_keys_.push_back({t, q.closed});
  wrist_keys_.push_back({t, grasp});
  actions_.push_back({t, MotionPhase::Hold, "lift"});
  t += jittered(0.5);
  wrist_keys_.push_back({t, lifted});
  finger_keys_.push_back({t, q.closed});
  actions_.push_back({t, MotionPhase::Hold, "press"});
  t += jittered(0.6);
  finger_keys_.push_back({t, q.pressed});
  t += jittered(0.8);
  finger_keys_.push_back({t, q.pressed});
  wrist_keys_.push_back({t, lifted});
  actions_.push_back({t, MotionPhase::Hold, "ease off"});
  t += jittered(0.4);
  finger_keys_.push_back({t, q.closed});
  actions_.push_back({t, MotionPhase::Hold, "set down"});
  t += jittered(0.6);
  wrist_keys_.push_back({t, grasp});
  finger_keys_.push_back({t, q.closed});
  actions_.push_back({t, MotionPhase::Release, "release"});
  t += jittered(0.5);
  finger_keys_.push_back({t, q.open});
  wrist_keys_.push_back({t, grasp});
  actions_.push_back({t, MotionPhase::Rest, "retreat"});
  t += jittered(0.7);
  wrist_keys_.push_back({t, hover});
  finger_keys_.push_back({t, relaxed_posture()});
}

void TaskEngine::script_ball(const WristPose& grasp, const WristPose& hover) {
  const double squeeze =
      draw_normal("squeeze", spec_.op("squeeze_mean"), spec_.op("squeeze_sd"), 0.2, 2.0);
  const double delay = draw_normal("release_delay_s", spec_.op("release_delay_mean_s"),
                                   spec_.op("release_delay_sd_s"), -1.0, 1.5);
  const double aim = spec_.op("aim_sd_m");
  const double ax = draw_normal("basket_aim_x_m", 0.0, aim, -3 * aim, 3 * aim);
  const double ay = draw_normal("basket_aim_y_m", 0.0, aim, -3 * aim, 3 * aim);
  const TaskStartPose* basket = start_of("basket");
  const mjModel& m = human_->hand().model();
  const int b = mj_name2id(&m, mjOBJ_BODY, "basket");
  std::array<double, 3> basket_at{m.body_pos[3 * b], m.body_pos[3 * b + 1], 0.0};
  if (basket) basket_at = basket->position_m;
  const double carry_z = spec_.op("carry_height_m");
  const WristPose lifted = shifted(grasp, 0, 0, carry_z - grasp.position_m[2]);
  // Over the basket: the palm where it held the ball, the ball above the centre.
  const double dx = basket_at[0] + ax - (grasp.position_m[0] - spec_.palm_offset_m[0]);
  const double dy = basket_at[1] + ay - (grasp.position_m[1] - spec_.palm_offset_m[1]);
  const WristPose over = shifted(lifted, dx - 0.0, dy, 0.0);
  const JointVector open = task_preshape(grasp_);
  const JointVector closed = task_closed(grasp_, squeeze);
  // Index, middle and ring wrap the ball first and the thumb and little
  // finger close on it later: closing all five together let the thumb and
  // the little finger, which reach it first, push it toward the wrist out of
  // the middle fingers' reach (docs/TASKS.md).
  JointVector middle_three = open;
  for (const Finger f : {Finger::Index, Finger::Middle, Finger::Ring}) {
    for (std::size_t j = 0; j < kJointsPerFinger; ++j) {
      const std::size_t i = HandLayout::index(f, j);
      middle_three[i] = closed[i];
    }
  }
  const double late_s = draw_normal("late_finger_delay_s", spec_.op("late_finger_delay_mean_s"),
                                    spec_.op("late_finger_delay_sd_s"), 0.0, 1.0);
  double t = script_approach(grasp, hover, open);
  t += jittered(0.5);
  finger_keys_.push_back({t, middle_three});
  t += late_s;
  finger_keys_.push_back({t, middle_three});
  t += jittered(0.4);
  finger_keys_.push_back({t, closed});
  // The operator lets the grip settle and lifts slowly, so the ball rises
  // with the hand rather than being jerked out of the fingers.
  t += jittered(0.3);
  wrist_keys_.push_back({t, grasp});
  actions_.push_back({t, MotionPhase::Hold, "lift"});
  t += jittered(spec_.op("lift_s"));
  wrist_keys_.push_back({t, lifted});
  actions_.push_back({t, MotionPhase::Hold, "carry"});
  t += jittered(1.0);
  wrist_keys_.push_back({t, over});
  const double t_release = std::max(t + delay, finger_keys_.back().t_s + 0.05);
  finger_keys_.push_back({t_release, closed});
  finger_keys_.push_back({t_release + jittered(0.3), open});
  actions_.push_back({t_release, MotionPhase::Release, "release"});
  std::sort(actions_.begin(), actions_.end(),
            [](const Action& a, const Action& c) { return a.t_s < c.t_s; });
  t = std::max(t, t_release + 0.3) + jittered(0.8);
  wrist_keys_.push_back({t, over});
  actions_.push_back({t, MotionPhase::Rest, "retreat"});
  t += jittered(0.6);
  wrist_keys_.push_back({t, shifted(over, 0, 0, 0.05)});
  finger_keys_.push_back({t, relaxed_posture()});
}

void TaskEngine::script_wipe(const WristPose& grasp, const WristPose& hover) {
  // A wiping pad is not picked up: the flat hand presses down on it and the
  // palm's friction (higher against the pad than the pad's against the
  // table) drags it along, so the pad stays on the table from start to end
  // and the contact is what the task stresses. `grasp` is the palm resting
  // on the pad's top; the press goes below it.
  const double press =
      draw_normal("press_m", spec_.op("press_mean_m"), spec_.op("press_sd_m"), -0.01, 0.02);
  const double pitch =
      draw_normal("row_pitch_m", spec_.op("pitch_mean_m"), spec_.op("pitch_sd_m"), 0.0, 0.12);
  const double ms = spec_.op("sweep_margin_sd_m");
  const double margin = draw_normal("sweep_margin_m", 0.0, ms, -3 * ms, 3 * ms);
  const double speed = spec_.op("sweep_speed_m_s");
  const TaskStartPose* region = start_of("wipe_region");
  const mjModel& m = human_->hand().model();
  const int rb = mj_name2id(&m, mjOBJ_BODY, "wipe_region");
  const int pad_geom = mj_name2id(&m, mjOBJ_GEOM, "wipe_pad");
  if (rb < 0 || pad_geom < 0)
    throw ConfigError(spec_.scene.string() + ": the wipe task needs wipe_region and wipe_pad");
  std::array<double, 3> centre{m.body_pos[3 * rb], m.body_pos[3 * rb + 1], 0.0};
  if (region) centre = region->position_m;
  const double pad_half_x = m.geom_size[3 * pad_geom];
  const double pad_half_y = m.geom_size[3 * pad_geom + 1];
  const double half_x = spec_.success("region_half_x_m");
  const double half_y = spec_.success("region_half_y_m");
  // On the way to the region the operator turns the hand (and the pad under
  // it) square to the region's edges.
  WristPose square = grasp;
  square.orientation_wxyz = spec_.palm_quat_wxyz;
  const TaskStartPose* pad = start_of(spec_.grasp_body);
  const int pb = mj_name2id(&m, mjOBJ_BODY, spec_.grasp_body.c_str());
  std::array<double, 3> pad_at{m.body_pos[3 * pb], m.body_pos[3 * pb + 1], m.body_pos[3 * pb + 2]};
  if (pad) pad_at = pad->position_m;
  // The palm keeps its place on the pad: the pad centre at (x, y) puts the
  // palm at (x, y) + the palm offset, pressed by `press`.
  const auto palm_at = [&](double x, double y) {
    WristPose p = square;
    p.position_m = {x + spec_.palm_offset_m[0], y + spec_.palm_offset_m[1],
                    grasp.position_m[2] - press};
    return p;
  };
  const double reach = std::max(0.0, half_x - pad_half_x + margin);
  const double x0 = centre[0] - reach;
  const double x1 = centre[0] + reach;
  // Enough rows at this pitch for the pad's width to span the region's.
  const double span_y = std::max(0.0, 2.0 * (half_y - pad_half_y));
  const int rows = pitch > 1e-3 ? 1 + static_cast<int>(std::ceil(span_y / pitch - 1e-6)) : 1;
  draws_["rows"] = rows;
  const double y_first = centre[1] - 0.5 * pitch * (rows - 1);
  const JointVector flat = relaxed_posture();
  WristPose pressed_on_pad = grasp;
  pressed_on_pad.position_m[2] -= press;
  double t = 0.0;
  wrist_keys_ = {{0.0, hover}};
  finger_keys_ = {{0.0, flat}};
  actions_ = {{0.0, MotionPhase::Approach, "approach"}};
  t += jittered(1.0);
  wrist_keys_.push_back({t, grasp});
  actions_.push_back({t, MotionPhase::Close, "press"});
  t += jittered(0.4);
  wrist_keys_.push_back({t, pressed_on_pad});
  actions_.push_back({t, MotionPhase::Hold, "drag to region"});
  const double to_region_m = std::hypot(x0 - pad_at[0], y_first - pad_at[1]);
  t += jittered(0.3 + to_region_m / speed);
  wrist_keys_.push_back({t, palm_at(x0, y_first)});
  actions_.push_back({t, MotionPhase::Hold, "wipe"});
  const double sweep_s = (x1 - x0) / speed;
  for (int r = 0; r < rows; ++r) {
    const double y = y_first + pitch * r;
    const bool forward = r % 2 == 0;
    if (r > 0) {
      t += jittered(0.3);
      wrist_keys_.push_back({t, palm_at(forward ? x0 : x1, y)});
    }
    t += jittered(sweep_s);
    wrist_keys_.push_back({t, palm_at(forward ? x1 : x0, y)});
  }
  const WristPose last = wrist_keys_.back().pose;
  actions_.push_back({t, MotionPhase::Release, "lift off"});
  t += jittered(0.4);
  wrist_keys_.push_back({t, shifted(last, 0, 0, press + 0.02)});
  actions_.push_back({t, MotionPhase::Rest, "retreat"});
  t += jittered(0.6);
  wrist_keys_.push_back({t, shifted(last, 0, 0, press + 0.02 + spec_.approach_m)});
  finger_keys_.push_back({t, flat});
}

WristPose TaskEngine::wrist_at(double t_s) const {
  if (t_s <= wrist_keys_.front().t_s) return wrist_keys_.front().pose;
  for (std::size_t i = 1; i < wrist_keys_.size(); ++i) {
    const WristKey& a = wrist_keys_[i - 1];
    const WristKey& b = wrist_keys_[i];
    if (t_s > b.t_s) continue;
    const double s = min_jerk((t_s - a.t_s) / std::max(b.t_s - a.t_s, 1e-6));
    WristPose p;
    for (std::size_t k = 0; k < 3; ++k)
      p.position_m[k] = a.pose.position_m[k] + (b.pose.position_m[k] - a.pose.position_m[k]) * s;
    p.orientation_wxyz = quat_slerp(a.pose.orientation_wxyz, b.pose.orientation_wxyz, s);
    return p;
  }
  return wrist_keys_.back().pose;
}

JointVector TaskEngine::fingers_at(double t_s) const {
  if (t_s <= finger_keys_.front().t_s) return finger_keys_.front().posture;
  for (std::size_t i = 1; i < finger_keys_.size(); ++i) {
    const FingerKey& a = finger_keys_[i - 1];
    const FingerKey& b = finger_keys_[i];
    if (t_s > b.t_s) continue;
    const double s = min_jerk((t_s - a.t_s) / std::max(b.t_s - a.t_s, 1e-6));
    JointVector q{};
    for (std::size_t j = 0; j < kJointCount; ++j)
      q[j] = a.posture[j] + (b.posture[j] - a.posture[j]) * s;
    return q;
  }
  return finger_keys_.back().posture;
}

const TaskTickOutput& TaskEngine::tick() {
  const double t = static_cast<double>(ticks_ + 1) * kTickS;
  out_.phase_label.reset();
  while (next_action_ < actions_.size() && actions_[next_action_].t_s <= t) {
    phase_ = actions_[next_action_].phase;
    out_.phase_label = actions_[next_action_].label;
    ++next_action_;
  }
  wrist_ = wrist_at(t);
  human_->hand().set_mount_pose(wrist_);
  const HumanSample& h = human_->step(HandLayout::wuji().clamp(fingers_at(t)), phase_);
  detector_->update(human_->hand().model(), human_->hand().data(), h.contact);
  ++ticks_;
  out_.device_ns = time_ns();
  out_.human.t = {out_.device_ns, 0};
  out_.human.seq = seq_++;
  out_.human.angle_rad = h.encoder_rad;
  out_.has_pose = ticks_ % kPoseEveryTicks == 0;
  if (out_.has_pose) {
    const WristPose reading = t265_.read(wrist_, static_cast<double>(kPoseEveryTicks) * kTickS);
    out_.pose.t = {out_.device_ns, 0};
    out_.pose.position_m = reading.position_m;
    out_.pose.orientation_wxyz = reading.orientation_wxyz;
    out_.pose.tracker_confidence = 3;
  }
  return out_;
}

}  // namespace seedumi
