#include "core/samples/samples.hpp"

#include <array>

namespace seedumi {
namespace {
constexpr std::array<std::string_view, kStreamKindCount> kStreamNames = {
    "human_encoders", "robot_encoders", "robot_commands", "robot_joint_state",
    "wrist_pose",     "fisheye",        "events",
};
}  // namespace

std::string_view stream_name(StreamKind kind) {
  return kStreamNames.at(static_cast<std::size_t>(kind));
}

std::optional<StreamKind> stream_kind_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kStreamNames.size(); ++i) {
    if (kStreamNames[i] == name) return static_cast<StreamKind>(i);
  }
  return std::nullopt;
}

std::string_view event_kind_name(EventKind kind) {
  switch (kind) {
    case EventKind::Start:
      return "start";
    case EventKind::Stop:
      return "stop";
    case EventKind::Mark:
      return "mark";
    case EventKind::Label:
      return "label";
  }
  return "unknown";
}

}  // namespace seedumi
