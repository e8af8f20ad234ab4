#pragma once
// One line under the episode table: which datasets the current episode went
// into (format, condition, folder, its episode number there), so a researcher
// sees at a glance whether a demo is already in a training set. The tooltip
// has the full paths and dates.
#include <vector>

#include <QLabel>
#include <QString>

#include "core/catalog/catalog_types.hpp"

namespace seedumi {

// "Not in any dataset yet" or "In 2 datasets: LeRobot P- demos_v1 (episode 3, 90 frames) · ...".
QString describe_exports(const std::vector<EpisodeExport>& exports);

class EpisodeExportsLine : public QLabel {
  Q_OBJECT
 public:
  explicit EpisodeExportsLine(QWidget* parent = nullptr);
  void showExports(const std::vector<EpisodeExport>& exports);
  void showNothing();  // no current episode
};

}  // namespace seedumi
