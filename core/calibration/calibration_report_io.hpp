#pragma once
// A calibration report read back from its JSON (to_json(CalibrationReport): report.json of a
// stored mapping, the catalog's metrics, `calibrate all --json`), so a stored mapping's report
// can be shown again (the Mapping panel's Report…) with the views the wizard uses. What comes
// back is what the JSON holds: the figures, seeds, objects, options and rounds; never the
// fitted models (those live in the artifact folder) and, per joint, no sample counts (each
// joint is taken to have the overall count: every evaluated sample scores all 20 joints).
#include <string>

#include <nlohmann/json.hpp>

#include "core/calibration/calibration_types.hpp"

namespace seedumi {

// ConfigError naming `source` and the field when a figure the report needs is missing or of
// the wrong type. Keys it does not know are ignored (newer reports read in older studios).
CalibrationReport report_from_json(const nlohmann::json& j, const std::string& source);

}  // namespace seedumi
