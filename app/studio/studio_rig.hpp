#pragma once
// The devices the studio opened, behind the hub they push into: the MuJoCo
// rig by default, the synthetic stand-in, or whatever a rig file names.
#include <memory>
#include <optional>
#include <string>

#include "app/studio/studio_options.hpp"
#include "core/stream/stream_hub.hpp"
#include "drivers/registry/live_rig.hpp"
#include "widgets/fisheye_view.hpp"

namespace seedumi::studio {

class StudioRig {
 public:
  explicit StudioRig(const std::string& rig_argument);  // ConfigError for a bad rig
  ~StudioRig();
  StudioRig(const StudioRig&) = delete;
  StudioRig& operator=(const StudioRig&) = delete;

  void start();
  void stop();
  StreamHub& hub() { return hub_; }
  const StreamHub& hub() const { return hub_; }
  const std::string& name() const { return rig_.name(); }  // recorded in each episode header
  // The camera's lens, for the fisheye view's undistortion, when the rig has a
  // camera that reports one (the sim fisheye); none for the synthetic stand-in.
  std::optional<FisheyeLens> fisheye_lens();

 private:
  StreamHub hub_;  // declared first: the rig pushes into it until it is gone
  LiveRig rig_;
};

}  // namespace seedumi::studio
