#pragma once
// Where drivers deliver samples. Every call must return quickly and never
// block on I/O: drivers call it from their capture threads.
#include "core/samples/samples.hpp"

namespace seedumi {

enum class EncoderSide : std::uint8_t { Human = 0, Robot };
inline StreamKind stream_of(EncoderSide side) {
  return side == EncoderSide::Human ? StreamKind::HumanEncoders : StreamKind::RobotEncoders;
}

class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void on_encoders(EncoderSide side, const EncoderSample& sample) = 0;
  virtual void on_command(const JointCommandSample& sample) = 0;
  virtual void on_joint_state(const JointStateSample& sample) = 0;
  virtual void on_pose(const PoseSample& sample) = 0;
  virtual void on_frame(const FrameSample& sample) = 0;
  virtual void on_event(const EventSample& sample) = 0;
};

}  // namespace seedumi
