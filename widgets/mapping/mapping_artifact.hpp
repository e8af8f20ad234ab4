#pragma once
// Writing the wizard's accepted P+ mapping as an artifact folder: model.pt and
// metadata.json through learn::save_artifact (what paired replay and Python
// load), plus calibration.json with the whole report and the options that
// produced it (the provenance the Mapping panel shows). Qt-free.
#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "core/time/clock.hpp"
#include "drivers/calibration/calibration_pipeline.hpp"

namespace seedumi {

inline constexpr const char* kCalibrationFileName = "calibration.json";

// "map-YYYYMMDD-HHMMSS-xxxx" (UTC; xxxx four hex digits of `salt`), a valid catalog mapping uid.
std::string new_mapping_uid(TimeNs realtime_ns, std::uint64_t salt);

// "tiny", "quick", "paper".
std::string scale_name(CalibrationScale scale);

// What the registry stores as the model's metrics: the report's JSON summary (P−, P+ and the
// polynomial overall / free / contact and per object, the rounds) with the options.
nlohmann::json mapping_metrics_json(const CalibrationReport& report, CalibrationScale scale);

struct WrittenArtifact {
  std::filesystem::path folder;
  std::string uid;
  std::string metrics_json;  // mapping_metrics_json(), dumped
};

// Writes the report's P+ model into folder (created; it must not exist yet, so an earlier
// model is never overwritten). ConfigError when the report has no P+ model or no evaluation
// yet, or the folder exists; IoError when it cannot be written.
WrittenArtifact write_mapping_artifact(const CalibrationReport& report, CalibrationScale scale,
                                       const std::string& rig, const std::string& uid,
                                       const std::filesystem::path& folder);

}  // namespace seedumi
