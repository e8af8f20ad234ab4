#include "core/hand/hand_layout.hpp"

#include <algorithm>

namespace seedumi {
namespace {

// Vendor URDF limits (rad), ecosystem.md. Thumb: cmc_flex, cmc_abd, mcp, ip.
constexpr JointLimits kThumbCmcFlex{-1.187, 1.291};
constexpr JointLimits kThumbCmcAbd{-1.484, 0.698};
constexpr JointLimits kThumbMcp{-1.047, 1.57};
constexpr JointLimits kThumbIp{-1.047, 1.57};
// Fingers: mcp_flex, mcp_abd, pip, dip.
constexpr JointLimits kMcpFlex{-1.047, 1.57};
constexpr JointLimits kMcpAbd{-0.698, 0.698};
constexpr JointLimits kPip{-1.047, 2.094};
constexpr JointLimits kDip{-1.047, 1.57};

std::array<JointInfo, kJointCount> make_wuji_table() {
  return {{
      {"thumb_cmc_flex", Finger::Thumb, 0, kThumbCmcFlex},
      {"thumb_cmc_abd", Finger::Thumb, 1, kThumbCmcAbd},
      {"thumb_mcp", Finger::Thumb, 2, kThumbMcp},
      {"thumb_ip", Finger::Thumb, 3, kThumbIp},
      {"index_mcp_flex", Finger::Index, 0, kMcpFlex},
      {"index_mcp_abd", Finger::Index, 1, kMcpAbd},
      {"index_pip", Finger::Index, 2, kPip},
      {"index_dip", Finger::Index, 3, kDip},
      {"middle_mcp_flex", Finger::Middle, 0, kMcpFlex},
      {"middle_mcp_abd", Finger::Middle, 1, kMcpAbd},
      {"middle_pip", Finger::Middle, 2, kPip},
      {"middle_dip", Finger::Middle, 3, kDip},
      {"ring_mcp_flex", Finger::Ring, 0, kMcpFlex},
      {"ring_mcp_abd", Finger::Ring, 1, kMcpAbd},
      {"ring_pip", Finger::Ring, 2, kPip},
      {"ring_dip", Finger::Ring, 3, kDip},
      {"little_mcp_flex", Finger::Little, 0, kMcpFlex},
      {"little_mcp_abd", Finger::Little, 1, kMcpAbd},
      {"little_pip", Finger::Little, 2, kPip},
      {"little_dip", Finger::Little, 3, kDip},
  }};
}

}  // namespace

const HandLayout& HandLayout::wuji() {
  // Function-local constant: immutable table, initialised once, not mutable global state.
  static const HandLayout layout(make_wuji_table());
  return layout;
}

std::optional<std::size_t> HandLayout::index_of(std::string_view name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == name) return i;
  }
  return std::nullopt;
}

std::string_view HandLayout::finger_name(Finger finger) {
  switch (finger) {
    case Finger::Thumb:
      return "thumb";
    case Finger::Index:
      return "index";
    case Finger::Middle:
      return "middle";
    case Finger::Ring:
      return "ring";
    case Finger::Little:
      return "little";
  }
  return "unknown";
}

JointVector HandLayout::lower_limits() const {
  JointVector v{};
  for (std::size_t i = 0; i < kJointCount; ++i) v[i] = joints_[i].limits.lower_rad;
  return v;
}

JointVector HandLayout::upper_limits() const {
  JointVector v{};
  for (std::size_t i = 0; i < kJointCount; ++i) v[i] = joints_[i].limits.upper_rad;
  return v;
}

JointVector HandLayout::clamp(const JointVector& angles_rad) const {
  JointVector v{};
  for (std::size_t i = 0; i < kJointCount; ++i) {
    v[i] = std::clamp(angles_rad[i], joints_[i].limits.lower_rad, joints_[i].limits.upper_rad);
  }
  return v;
}

}  // namespace seedumi
