#include "widgets/mapping/mapping_registry.hpp"

#include <array>
#include <utility>

namespace seedumi {
namespace {

constexpr std::array<std::pair<MappingState, std::string_view>, 4> kStateNames{{
    {MappingState::Candidate, "candidate"},
    {MappingState::Active, "active"},
    {MappingState::Retired, "retired"},
    {MappingState::Rejected, "rejected"},
}};

}  // namespace

std::string_view mapping_state_name(MappingState state) {
  for (const auto& [s, name] : kStateNames)
    if (s == state) return name;
  return "unknown";
}

std::optional<MappingState> mapping_state_from_name(std::string_view name) {
  for (const auto& [s, n] : kStateNames)
    if (n == name) return s;
  return std::nullopt;
}

}  // namespace seedumi
