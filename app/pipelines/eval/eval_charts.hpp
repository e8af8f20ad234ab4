#pragma once
// The report's pictures, drawn with OpenCV: the Table-1 matrix as a heatmap
// table (report.png) and the collection-efficiency bars (efficiency.png).
#include <filesystem>

#include "core/eval/efficiency.hpp"
#include "core/eval/eval_report.hpp"

namespace seedumi {

// IoError naming the file when it cannot be written.
void write_report_png(const EvalReport& report, const std::filesystem::path& file);
void write_efficiency_png(const EfficiencyReport& report, const std::filesystem::path& file);

}  // namespace seedumi
