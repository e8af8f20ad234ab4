#pragma once
// The Table-1 matrix of a campaign report in a QTableWidget: a row per task and a mean row,
// a column per backbone x condition and a task-mean column. Each cell shows the success rate
// with its Wilson 95 % interval and how many rollouts are done, tinted from red (0) to green
// (1); a cell with nothing labelled yet is grey and says how far it got.
#include <QColor>
#include <QString>

#include "core/eval/eval_report.hpp"

class QTableWidget;

namespace seedumi {

// Fills `table` (rows, columns, headers, items) from the report.
void fill_eval_matrix(QTableWidget& table, const EvalReport& report);

// The cell's text: "0.85 [0.64, 0.95]\n17/20" style.
QString eval_cell_text(const CellResult& cell);
// Red at 0, amber at 0.5, green at 1; grey without a rate.
QColor eval_rate_color(const std::optional<double>& rate);
// "P+ − P−: spray/act +0.25, ball/act −0.05", or empty when the campaign has no lift.
QString eval_lift_text(const EvalReport& report);

}  // namespace seedumi
