#pragma once
// The "Mapping" dock: the rig's active mapping with its metrics (P−, P+ and the
// polynomial baseline, free space vs contact) and provenance (scale, options,
// training and held-out seeds), the history of fitted models with "Make active"
// to switch back to an earlier one, "Calibrate…" (the wizard), and the
// discrepancy of a chosen human episode against each of its replays.
#include <filesystem>
#include <string>
#include <vector>

#include <QPointer>
#include <QWidget>

#include "widgets/mapping/calibration_backend.hpp"
#include "widgets/mapping/mapping_registry.hpp"

class QComboBox;
class QDialog;
class QLabel;
class QPushButton;
class QTableWidget;

namespace seedumi {

class CalibrationReportView;
class CalibrationWizard;
class ReplayDiscrepancyPlot;
class ReviewCatalog;

class MappingPanel : public QWidget {
  Q_OBJECT
 public:
  // registry and calibration must outlive the panel; calibration may be nullptr (no
  // Calibrate button), catalog too (no discrepancy section).
  MappingPanel(MappingRegistry& registry, std::string rig, CalibrationBackend* calibration,
               ReviewCatalog* catalog, QWidget* parent = nullptr);

  // Re-reads the registry (and the catalog's human episodes).
  void refresh();
  // Opens the calibration wizard (one at a time); it refreshes this panel on accept. nullptr
  // without a calibration backend.
  CalibrationWizard* openWizard();
  CalibrationWizard* wizard() const;  // nullptr when none is open
  // Makes the history's selected model the rig's active one; false (with the reason shown)
  // when the registry refuses.
  bool makeSelectedActive();
  // Shows the selected model's calibration report (read back from its catalog metrics) in a
  // dialog with the wizard's report view; nullptr (with the reason shown) when there is no
  // selection or the metrics cannot be read as a report.
  QDialog* openReport();
  bool selectModel(const QString& uid);
  // Plots the human episode against each of its replays; false with the reason shown.
  bool showDiscrepancy(const QString& human_uid);

  QTableWidget* historyTable() const { return history_; }
  QTableWidget* metricsTable() const { return metrics_; }
  QLabel* activeLabel() const { return active_; }
  QLabel* messageLabel() const { return message_; }
  QPushButton* makeActiveButton() const { return make_active_; }
  QPushButton* reportButton() const { return report_; }
  CalibrationReportView* reportView() const { return report_view_; }
  ReplayDiscrepancyPlot* discrepancyPlot() const { return plot_; }
  QComboBox* episodeBox() const { return episodes_; }

 signals:
  void activeMappingChanged(const QString& uid);

 private:
  void showDetails(const MappingEntry& entry);
  void selectionChanged();
  void showMessage(const QString& text, bool problem);

  MappingRegistry& registry_;
  std::string rig_;
  CalibrationBackend* calibration_ = nullptr;
  ReviewCatalog* catalog_ = nullptr;
  std::vector<MappingEntry> models_;  // as the history table lists them
  QLabel* active_ = nullptr;
  QTableWidget* metrics_ = nullptr;
  QLabel* provenance_ = nullptr;
  QTableWidget* history_ = nullptr;
  QPushButton* make_active_ = nullptr;
  QPushButton* report_ = nullptr;
  QDialog* report_dialog_ = nullptr;  // made on first use, reused
  CalibrationReportView* report_view_ = nullptr;
  QLabel* message_ = nullptr;
  QComboBox* episodes_ = nullptr;
  ReplayDiscrepancyPlot* plot_ = nullptr;
  QPointer<CalibrationWizard> wizard_;
};

}  // namespace seedumi
