#include "core/storage/manifest.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "core/errors.hpp"

namespace seedumi {
namespace {
bool skipped(const std::string& name) {
  return name == kManifestFile || name == ".lock" || name.ends_with(".tmp");
}
}  // namespace

Manifest build_manifest(const std::filesystem::path& folder, std::string episode_uid,
                        std::string status) {
  Manifest m{std::move(episode_uid), std::move(status), {}};
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    const auto name = entry.path().filename().string();
    if (skipped(name)) continue;
    m.files.push_back({name, digest_file(entry.path())});
  }
  std::sort(m.files.begin(), m.files.end(),
            [](const ManifestEntry& a, const ManifestEntry& b) { return a.name < b.name; });
  return m;
}

void write_manifest(const std::filesystem::path& folder, const Manifest& manifest) {
  nlohmann::json j;
  j["format"] = "seedumi-manifest";
  j["format_version"] = 1;
  j["episode_uid"] = manifest.episode_uid;
  j["status"] = manifest.status;
  j["files"] = nlohmann::json::array();
  for (const auto& f : manifest.files) {
    j["files"].push_back({{"name", f.name}, {"bytes", f.digest.bytes}, {"crc32", f.digest.crc32}});
  }
  write_file_atomically(folder / kManifestFile, j.dump(2) + "\n");
}

Manifest read_manifest(const std::filesystem::path& folder) {
  const auto path = folder / kManifestFile;
  if (!std::filesystem::exists(path)) {
    throw FormatError(folder.string() + ": not an episode folder (no " + kManifestFile + ")");
  }
  const auto text = read_small_file(path);
  Manifest m;
  try {
    const auto j = nlohmann::json::parse(text);
    if (j.value("format", "") != "seedumi-manifest") {
      throw FormatError(path.string() + ": not a SEED-UMI manifest");
    }
    m.episode_uid = j.at("episode_uid").get<std::string>();
    m.status = j.at("status").get<std::string>();
    for (const auto& f : j.at("files")) {
      m.files.push_back({f.at("name").get<std::string>(),
                         {f.at("bytes").get<std::uint64_t>(), f.at("crc32").get<std::uint32_t>()}});
    }
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(path.string() + ": corrupt manifest: " + e.what());
  }
  return m;
}

void verify_manifest(const std::filesystem::path& folder, const Manifest& manifest) {
  for (const auto& f : manifest.files) {
    const auto path = folder / f.name;
    if (!std::filesystem::exists(path)) throw FormatError(path.string() + ": file is missing");
    const auto d = digest_file(path);
    if (d.bytes != f.digest.bytes) {
      throw FormatError(path.string() + ": size is " + std::to_string(d.bytes) +
                        " bytes, manifest says " + std::to_string(f.digest.bytes) +
                        " (truncated or replaced)");
    }
    if (d.crc32 != f.digest.crc32) {
      throw FormatError(path.string() + ": checksum mismatch (the file is corrupt)");
    }
  }
}

}  // namespace seedumi
