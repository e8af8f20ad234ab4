#include "core/build_info.hpp"

// Both come from core/CMakeLists.txt as compile definitions of this file alone, so a new
// revision recompiles one file.
#ifndef SEEDUMI_VERSION
#define SEEDUMI_VERSION "unknown"
#endif
#ifndef SEEDUMI_GIT_REVISION
#define SEEDUMI_GIT_REVISION "unknown"
#endif

namespace seedumi {

std::string studio_version() {
  return SEEDUMI_VERSION;
}
std::string git_revision() {
  return SEEDUMI_GIT_REVISION;
}

}  // namespace seedumi
