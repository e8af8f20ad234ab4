#pragma once
// What build of the studio wrote a file (mapping provenance, dataset manifests): the project
// version and the git revision at configure time ("unknown" outside a git checkout).
#include <string>

namespace seedumi {

std::string studio_version();
std::string git_revision();

}  // namespace seedumi
