// The history memory a calibration ran with is in its report's options and reads back; a report
// from before the memory existed reads as off; an unknown name is refused by field.
#include <gtest/gtest.h>

#include "core/calibration/calibration_report_io.hpp"
#include "core/errors.hpp"

namespace seedumi {
namespace {

CalibrationReport report_with(HistoryMemory memory) {
  CalibrationReport r;
  r.options.history_memory = memory;
  MappingEvaluation e;
  e.name = "p_plus";
  r.mappings.push_back(e);
  return r;
}

TEST(CalibrationReportHistoryMemory, TheOptionIsRecordedAndReadsBack) {
  const nlohmann::json j = to_json(report_with(HistoryMemory::ContactOnset));
  EXPECT_EQ(j["options"]["history_memory"], "contact-onset");
  EXPECT_EQ(report_from_json(j, "r").options.history_memory, HistoryMemory::ContactOnset);
  EXPECT_EQ(to_json(report_with(HistoryMemory::Off))["options"]["history_memory"], "off");
}

TEST(CalibrationReportHistoryMemory, AnOlderReportReadsOffAndAnUnknownNameIsRefused) {
  nlohmann::json j = to_json(report_with(HistoryMemory::ContactOnset));
  j["options"].erase("history_memory");
  EXPECT_EQ(report_from_json(j, "r").options.history_memory, HistoryMemory::Off);
  j["options"]["history_memory"] = "multi-scale";
  try {
    (void)report_from_json(j, "mappings/m/report.json");
    FAIL() << "an unknown history memory was read";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("options.history_memory"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace seedumi
