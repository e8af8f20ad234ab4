#include "core/storage/data_root.hpp"

#include <cstdlib>
#include <fstream>
#include <system_error>

#include "core/errors.hpp"

namespace seedumi {

DataRoot DataRoot::resolve(const std::optional<std::filesystem::path>& explicit_path) {
  return resolve(DataRootSource{explicit_path, {}});
}

DataRoot DataRoot::resolve(const DataRootSource& source) {
  if (source.explicit_path && !source.explicit_path->empty())
    return DataRoot(*source.explicit_path);
  const auto env = [&](const char* name) -> std::string {
    if (!source.environment.empty()) {
      const auto it = source.environment.find(name);
      return it == source.environment.end() ? std::string() : it->second;
    }
    const char* value = std::getenv(name);
    return value ? std::string(value) : std::string();
  };
  if (const auto v = env("SEEDUMI_DATA"); !v.empty()) return DataRoot(v);
  if (const auto v = env("XDG_DATA_HOME"); !v.empty())
    return DataRoot(std::filesystem::path(v) / "seedumi");
  if (const auto v = env("HOME"); !v.empty()) {
    return DataRoot(std::filesystem::path(v) / ".local" / "share" / "seedumi");
  }
  throw ConfigError("cannot choose a data folder: pass --data DIR or set SEEDUMI_DATA");
}

void DataRoot::ensure_writable() const {
  for (const auto& dir : {root_, staging_dir(), episodes_dir()}) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw IoError(dir.string() + ": cannot create data folder: " + ec.message());
  }
  const auto probe = staging_dir() / ".write-probe";
  {
    std::ofstream out(probe, std::ios::binary | std::ios::trunc);
    out << "ok";
    out.flush();
    if (!out) throw IoError(root_.string() + ": data folder is not writable");
  }
  std::error_code ec;
  std::filesystem::remove(probe, ec);
}

}  // namespace seedumi
