// Mapping artifact folders and their catalog rows (see mapping_store.hpp).
#include "drivers/calibration/mapping_store.hpp"

#include <fstream>
#include <random>

#include "core/errors.hpp"
#include "core/hand/hand_layout.hpp"

namespace seedumi {

learn::ArtifactMetadata mapping_metadata(std::size_t k, std::vector<std::string> episodes) {
  learn::ArtifactMetadata meta;
  for (const auto& joint : HandLayout::wuji().joints()) meta.joint_order.emplace_back(joint.name);
  meta.history_length_k = k;
  meta.input_layout = learn::standard_input_layout(kJointCount, k);
  meta.training_episodes = std::move(episodes);
  return meta;
}

MappingRecord store_mapping(const DataRoot& root, Catalog& catalog, const MappingToStore& m) {
  if (m.model == nullptr) throw ConfigError("store_mapping: no model");
  const TimeNs now = realtime_now_ns();
  MappingRecord r;
  r.uid = make_mapping_uid(now, static_cast<std::uint32_t>(std::random_device{}()));
  r.rig = m.rig;
  r.kind = m.kind;
  r.relative_path = "mappings/" + r.uid;
  r.created_ns = now;
  r.validation = m.validation;
  r.notes = m.notes;
  r.parent_uid = m.parent_uid;
  r.metrics_json = m.metrics.dump();
  root.ensure_writable();
  const std::filesystem::path folder = root.path() / r.relative_path;
  learn::save_artifact(*m.model, m.metadata, folder);
  if (m.polynomial != nullptr) m.polynomial->save(folder / kPolynomialFileName);
  if (m.report) {
    std::ofstream out(folder / kReportFileName);
    out << m.report->dump(2) << '\n';
    if (!out) throw IoError("cannot write " + (folder / kReportFileName).string());
  }
  catalog.register_mapping(r);
  return r;
}

StoredMapping find_stored_mapping(const DataRoot& root, const Catalog& catalog,
                                  const std::string& uid) {
  const std::optional<MappingRecord> r = catalog.get_mapping(uid);
  if (!r)
    throw ConfigError("no mapping '" + uid + "' in " + catalog.path().string() +
                      " (see `seedumi mapping list`)");
  StoredMapping s{*r, root.path() / r->relative_path};
  if (!std::filesystem::is_regular_file(s.folder / learn::kMetadataFileName))
    throw ConfigError("mapping '" + uid + "': its folder " + s.folder.string() +
                      " holds no artifact (metadata.json missing)");
  return s;
}

std::size_t stored_history_length(const std::filesystem::path& folder) {
  const std::filesystem::path file = folder / learn::kMetadataFileName;
  std::ifstream in(file);
  if (!in) throw IoError("cannot read " + file.string());
  try {
    return nlohmann::json::parse(in).at("history_length_k").get<std::size_t>();
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(file.string() + ": no readable history_length_k (" + e.what() + ")");
  }
}

}  // namespace seedumi
