#include "core/policy/policy.hpp"

namespace seedumi {

std::string_view policy_failure_name(PolicyFailure failure) {
  switch (failure) {
    case PolicyFailure::Disconnected:
      return "disconnected";
    case PolicyFailure::ServerError:
      return "server error";
    case PolicyFailure::Protocol:
      return "protocol error";
    case PolicyFailure::BadObservation:
      return "bad observation";
  }
  return "unknown";
}

}  // namespace seedumi
