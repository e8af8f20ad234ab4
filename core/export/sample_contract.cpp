#include "core/export/sample_contract.hpp"

#include <algorithm>
#include <string>

#include "core/errors.hpp"

namespace seedumi {
namespace {

const Pose& require_first(const std::optional<Pose>& first, const char* what) {
  if (!first)
    throw ConfigError(std::string(what) +
                      ": wrist_frame RelativeToFirst needs the episode's first wrist pose");
  return *first;
}

}  // namespace

void validate(const SampleOptions& o) {
  if (!(o.fps > 0.0 && o.fps <= 1000.0))
    throw ConfigError("sample options: fps " + std::to_string(o.fps) + " is not in (0, 1000]");
  const auto bad_size = [](int px) { return px < 1 || px > 4096; };
  if (bad_size(o.image_width) || bad_size(o.image_height))
    throw ConfigError("sample options: image size " + std::to_string(o.image_width) + "x" +
                      std::to_string(o.image_height) + " is not in [1, 4096]");
  if (o.projection == ImageProjection::Pinhole)
    FisheyeUndistorter(o.lens, 1, 1, o.pinhole_fov_deg);  // throws what it refuses
}

std::size_t rotation_width(WristRotation rotation) {
  return rotation == WristRotation::Rot6d ? 6 : 3;
}
std::size_t wrist_width(const SampleOptions& o) {
  return 3 + rotation_width(o.wrist_rotation);
}
std::size_t state_width(const SampleOptions& o) {
  return kJointCount +
         (o.wrist_in_observation == WristInObservation::Included ? wrist_width(o) : 0);
}
std::size_t action_width(const SampleOptions& o) {
  return wrist_width(o) + kJointCount;
}

std::vector<std::string> wrist_names(const SampleOptions& o) {
  std::vector<std::string> names{"wrist_x_m", "wrist_y_m", "wrist_z_m"};
  if (o.wrist_rotation == WristRotation::Rot6d) {
    for (const char* n :
         {"wrist_r00", "wrist_r10", "wrist_r20", "wrist_r01", "wrist_r11", "wrist_r21"})
      names.emplace_back(n);
  } else {
    for (const char* n : {"wrist_rx_rad", "wrist_ry_rad", "wrist_rz_rad"}) names.emplace_back(n);
  }
  return names;
}

namespace {
std::vector<std::string> joint_names_rad() {
  std::vector<std::string> names;
  for (const JointInfo& j : HandLayout::wuji().joints())
    names.push_back(std::string(j.name) + "_rad");
  return names;
}
}  // namespace

std::vector<std::string> state_names(const SampleOptions& o) {
  std::vector<std::string> names = joint_names_rad();
  if (o.wrist_in_observation == WristInObservation::Included) {
    const auto w = wrist_names(o);
    names.insert(names.end(), w.begin(), w.end());
  }
  return names;
}

std::vector<std::string> action_names(const SampleOptions& o) {
  std::vector<std::string> names = wrist_names(o);
  const auto j = joint_names_rad();
  names.insert(names.end(), j.begin(), j.end());
  return names;
}

std::vector<double> wrist_features(const Pose& pose, const std::optional<Pose>& first,
                                   const SampleOptions& o) {
  const Pose p = o.wrist_frame == WristFrame::RelativeToFirst
                     ? relative_pose(require_first(first, "wrist features"), pose)
                     : Pose{pose.position_m, normalized(pose.orientation_wxyz)};
  std::vector<double> out(p.position_m.begin(), p.position_m.end());
  if (o.wrist_rotation == WristRotation::Rot6d) {
    const Rotation6d r = rot6d(p.orientation_wxyz);
    out.insert(out.end(), r.begin(), r.end());
  } else {
    const Vec3 r = axis_angle(p.orientation_wxyz);
    out.insert(out.end(), r.begin(), r.end());
  }
  return out;
}

std::vector<double> ObservationSample::state() const {
  std::vector<double> s(encoders_rad.begin(), encoders_rad.end());
  s.insert(s.end(), wrist_pose.begin(), wrist_pose.end());
  return s;
}

// The undistorted view is rendered at twice the policy size, then area-averaged down, so its
// bilinear lookups do not alias the fisheye's fine detail.
constexpr int kPinholeOversample = 2;

ObservationBuilder::ObservationBuilder(const SampleOptions& options) : options_(options) {
  validate(options_);
  if (options_.projection == ImageProjection::Pinhole)
    undistort_.emplace(options_.lens, kPinholeOversample * options_.image_width,
                       kPinholeOversample * options_.image_height, options_.pinhole_fov_deg);
}

void ObservationBuilder::build(const ObservationInputs& in, ObservationSample& out) {
  const SampleOptions& o = options_;
  if (undistort_) {
    undistort_->apply(in.frame, pinhole_);
    resize_to_rgb({pinhole_.data(), undistort_->width(), undistort_->height(), 0, in.frame.order},
                  o.image_width, o.image_height, out.image_rgb);
  } else {
    resize_to_rgb(in.frame, o.image_width, o.image_height, out.image_rgb);
  }
  out.image_width = o.image_width;
  out.image_height = o.image_height;
  out.encoders_rad = in.encoders_rad;
  out.wrist_pose.clear();
  if (o.wrist_in_observation == WristInObservation::Included) {
    if (!in.wrist_pose)
      throw ConfigError("observation: the options include the wrist pose, but none was given");
    out.wrist_pose = wrist_features(*in.wrist_pose, in.first_wrist_pose, o);
  }
}

void build_observation(const ObservationInputs& in, const SampleOptions& o,
                       ObservationSample& out) {
  ObservationBuilder(o).build(in, out);
}

ObservationSample build_observation(const ObservationInputs& in, const SampleOptions& o) {
  ObservationSample out;
  build_observation(in, o, out);
  return out;
}

void build_action(const ActionInputs& in, const SampleOptions& o, ActionSample& out) {
  out.values = wrist_features(in.wrist_pose, in.first_wrist_pose, o);
  out.values.insert(out.values.end(), in.hand_command_rad.begin(), in.hand_command_rad.end());
}

ActionSample build_action(const ActionInputs& in, const SampleOptions& o) {
  ActionSample out;
  build_action(in, o, out);
  return out;
}

DecodedAction decode_action(std::span<const double> action, const std::optional<Pose>& first,
                            const SampleOptions& o) {
  if (action.size() != action_width(o))
    throw ConfigError("decode action: " + std::to_string(action.size()) + " values, the options " +
                      "make actions " + std::to_string(action_width(o)) + " wide");
  Pose p;
  std::copy_n(action.begin(), 3, p.position_m.begin());
  if (o.wrist_rotation == WristRotation::Rot6d) {
    Rotation6d r{};
    std::copy_n(action.begin() + 3, 6, r.begin());
    p.orientation_wxyz = quaternion_from_rot6d(r);
  } else {
    p.orientation_wxyz = quaternion_from_axis_angle({action[3], action[4], action[5]});
  }
  DecodedAction out;
  out.wrist_pose = o.wrist_frame == WristFrame::RelativeToFirst
                       ? compose(require_first(first, "decode action"), p)
                       : p;
  const std::size_t w = wrist_width(o);
  std::copy_n(action.begin() + static_cast<std::ptrdiff_t>(w), kJointCount,
              out.hand_command_rad.begin());
  return out;
}

}  // namespace seedumi
