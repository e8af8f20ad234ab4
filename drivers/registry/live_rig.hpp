#pragma once
// The rig a `--rig` argument names, started and stopped as one: "sim" (the
// MuJoCo rig, the default), "synthetic" (the stand-in signal generator, no
// physics), or a rig file. Shared by the studio and the CLI.
#include <memory>
#include <string>

#include "core/stream/sample_sink.hpp"
#include "drivers/rig/rig_config.hpp"

namespace seedumi {

class Rig;
class SyntheticSource;

enum class CameraUse : std::uint8_t { On = 0, Off };

class LiveRig {
 public:
  LiveRig(const std::string& rig_argument, SampleSink& sink, CameraUse camera);
  // A rig config the caller has already loaded (and perhaps adjusted, e.g. `seedumi teleop`
  // setting the sim's robot_drive to external).
  LiveRig(RigConfig config, SampleSink& sink, CameraUse camera);
  ~LiveRig();
  LiveRig(const LiveRig&) = delete;
  LiveRig& operator=(const LiveRig&) = delete;
  void start();
  void stop();
  bool has_camera() const { return has_camera_; }
  const std::string& name() const { return name_; }
  Rig* rig() { return rig_.get(); }

 private:
  void build(RigConfig config, SampleSink& sink, CameraUse camera);
  std::string name_;
  bool has_camera_ = false;
  std::unique_ptr<Rig> rig_;
  std::unique_ptr<SyntheticSource> synthetic_;
};

}  // namespace seedumi
