#pragma once
// The sample contract: what one training sample (and one live policy
// observation) is, dimension by dimension. The exporter (EpisodeSampler) and
// the live policy client both build observations with build_observation() and
// read actions with the same layout, so what a policy was trained on and what
// it is fed at rollout cannot drift apart. docs/EXPORT.md describes it for
// dataset users.
//
// Paper M.3: the policy takes the raw wrist image I_t and the encoder vector
// e_t and predicts an action chunk of a 6-DoF wrist action and the 20-DoF
// hand command. Here:
//   observation: image RGB uint8 (H, W, 3); state = e_t (20, rad, HandLayout
//                order), optionally followed by the wrist pose (3 + 3 | 6)
//   action:      wrist position (3, m), wrist rotation (3 axis-angle rad | 6
//                rot6d), then the 20 hand joint commands (rad)
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/export/fisheye_undistort.hpp"
#include "core/export/image_resize.hpp"
#include "core/export/resample.hpp"
#include "core/hand/hand_layout.hpp"

namespace seedumi {

enum class WristRotation : std::uint8_t {
  AxisAngle = 1,  // 3 values, rad: UMI's robot0_eef_rot_axis_angle; 26-D actions
  Rot6d,          // 6 values: continuous (Zhou et al.), what Diffusion Policy trains best on
};

enum class WristFrame : std::uint8_t {
  Absolute = 1,     // the tracker's world frame (T265 odometry: origin where tracking began)
  RelativeToFirst,  // T_0^-1 * T_t, T_0 the first sample of the episode (or of the rollout)
};

enum class WristInObservation : std::uint8_t {
  Excluded = 1,  // paper M.3: image and e_t only
  Included,      // e_t followed by the wrist pose in observation.state
};

enum class ActionTiming : std::uint8_t {
  // action[k] = hand command in effect at tick k (held over [t_k, t_k + 1/fps)),
  // wrist pose at t_k. What LeRobot and ACT (real) datasets record for
  // absolute position targets: the command issued at the step whose
  // observation is stored with it. Chunked policies (ACT, DP, pi0.5) already
  // predict t_k .. t_k+L-1, so the future is in the chunk, not in a shift.
  SameTick = 1,
  // action[k] = command and wrist pose at t_{k+1}: the target the next step
  // reaches. For policies trained to predict one step ahead; the episode then
  // ends one tick earlier.
  NextTick,
};

enum class ImageProjection : std::uint8_t {
  Fisheye = 1,  // the frame as recorded: the 150 degree view the paper's policies see (M.3)
  // Undistorted through `lens` to a pinhole view spanning pinhole_fov_deg (the
  // rim of the fisheye, beyond it, is left out): for backbones pretrained on
  // perspective images.
  Pinhole,
};

struct SampleOptions {
  double fps = 30.0;  // ticks per second: the camera's nominal rate
  int image_width = 224;
  int image_height = 224;
  WristRotation wrist_rotation = WristRotation::AxisAngle;
  // Relative by default: the T265's world frame starts wherever tracking
  // started, so absolute poses of different sessions are not comparable;
  // relative to the first sample, every episode (and every rollout, relative
  // to the pose at policy start) starts at the identity.
  WristFrame wrist_frame = WristFrame::RelativeToFirst;
  WristInObservation wrist_in_observation = WristInObservation::Excluded;
  ActionTiming action_timing = ActionTiming::SameTick;
  ImageProjection projection = ImageProjection::Fisheye;
  FisheyeLens lens;                // the rig camera's; used by Pinhole only
  double pinhole_fov_deg = 120.0;  // Pinhole: the view's span across its wider side
};

// ConfigError naming the setting: fps not in (0, 1000], image size not in [1, 4096],
// and for Pinhole a lens or fov FisheyeUndistorter refuses.
void validate(const SampleOptions& options);

std::size_t rotation_width(WristRotation rotation);      // 3 or 6
std::size_t wrist_width(const SampleOptions& options);   // 3 + rotation_width
std::size_t state_width(const SampleOptions& options);   // 20 (+ wrist_width)
std::size_t action_width(const SampleOptions& options);  // wrist_width + 20

// One name per dimension, units in the name: joints as HandLayout::wuji()
// names them plus "_rad" ("index_mcp_flex_rad"); wrist "wrist_x_m" ..
// "wrist_z_m", then "wrist_rx_rad" .. "wrist_rz_rad" (axis-angle) or
// "wrist_r00", "wrist_r10", "wrist_r20", "wrist_r01", "wrist_r11", "wrist_r21"
// (rot6d: rotation matrix entries R[row][col], unitless).
std::vector<std::string> wrist_names(const SampleOptions& options);
std::vector<std::string> state_names(const SampleOptions& options);
std::vector<std::string> action_names(const SampleOptions& options);

// The wrist features (wrist_width values): position then rotation, in the
// frame options.wrist_frame asks for. `first` is required for RelativeToFirst
// (ConfigError without it).
std::vector<double> wrist_features(const Pose& pose, const std::optional<Pose>& first,
                                   const SampleOptions& options);

struct ObservationInputs {
  JointVector encoders_rad{};  // the latest e_t (NaN where a channel reported an error)
  // The latest wrist pose; needed when the observation includes it.
  std::optional<Pose> wrist_pose;
  // The episode's first wrist pose (live: the pose at policy start); needed for RelativeToFirst.
  std::optional<Pose> first_wrist_pose;
  ImageView frame;  // the raw decoded frame, any size, RGB or BGR
};

struct ObservationSample {
  int image_width = 0;
  int image_height = 0;
  std::vector<std::uint8_t> image_rgb;  // image_height * image_width * 3, row-major, RGB
  JointVector encoders_rad{};           // e_t
  std::vector<double> wrist_pose;       // empty unless WristInObservation::Included
  // observation.state: encoders then wrist pose, as state_names() lists them.
  std::vector<double> state() const;
};

struct ActionInputs {
  Pose wrist_pose;  // at the action's time (see ActionTiming)
  std::optional<Pose> first_wrist_pose;
  JointVector hand_command_rad{};
};

struct ActionSample {
  std::vector<double> values;  // action_width values, as action_names() lists them
};

// The one builder of observations: undistorts the frame if asked, resizes it
// to the options' size (RGB), copies e_t, adds the wrist pose if asked. One
// builder serves a whole episode or rollout: it keeps the undistort table and
// its buffers. ConfigError for bad options (at construction) or missing inputs.
class ObservationBuilder {
 public:
  explicit ObservationBuilder(const SampleOptions& options);
  void build(const ObservationInputs& in, ObservationSample& out);
  const SampleOptions& options() const { return options_; }

 private:
  SampleOptions options_;
  std::optional<FisheyeUndistorter> undistort_;
  std::vector<std::uint8_t> pinhole_;  // the undistorted frame, before the resize
};

// One-off builds (each makes its own ObservationBuilder: for Fisheye that is
// free, for Pinhole it rebuilds the table, so loops keep a builder instead).
void build_observation(const ObservationInputs& in, const SampleOptions& options,
                       ObservationSample& out);
ObservationSample build_observation(const ObservationInputs& in, const SampleOptions& options);

void build_action(const ActionInputs& in, const SampleOptions& options, ActionSample& out);
ActionSample build_action(const ActionInputs& in, const SampleOptions& options);

// The inverse, for the live client: one predicted action (action_width values)
// back to an absolute wrist target and hand command. RelativeToFirst needs
// `first` (the pose at policy start). Predicted rot6d is re-orthonormalised.
struct DecodedAction {
  Pose wrist_pose;
  JointVector hand_command_rad{};
};
DecodedAction decode_action(std::span<const double> action, const std::optional<Pose>& first,
                            const SampleOptions& options);

}  // namespace seedumi
