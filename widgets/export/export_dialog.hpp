#pragma once
// Export… (File menu, and the episode browser's selection): settings -> summary -> progress
// with Cancel -> result. The dialog sees the export pipeline only through ExportBackend.
#include <memory>
#include <string>
#include <vector>

#include <QDialog>

#include "widgets/export/export_backend.hpp"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QStackedWidget;

namespace seedumi {

class ExportDialog : public QDialog {
  Q_OBJECT
 public:
  enum class Page : std::uint8_t { Settings = 0, Summary, Progress, Result };

  // `uids`: the browser's selection (empty: every episode of the chosen condition's kind).
  // The backend must outlive the dialog.
  ExportDialog(ExportBackend& backend, std::vector<std::string> uids, QWidget* parent = nullptr);
  ~ExportDialog() override;

  Page page() const;
  // The request the settings page describes now.
  ExportRequest request() const;
  // Settings -> Summary (false, with the reason shown, when the backend refuses).
  bool showSummary();
  bool startExport();  // Summary -> Progress
  void cancelExport();

  QComboBox* formatBox() const { return format_; }
  QComboBox* conditionBox() const { return condition_; }
  QComboBox* mappingBox() const { return mapping_; }
  QComboBox* actImagesBox() const { return act_images_; }
  QLineEdit* destinationEdit() const { return destination_; }
  QLabel* messageLabel() const { return message_; }
  QLabel* summaryLabel() const { return summary_; }
  QLabel* resultLabel() const { return result_; }
  QProgressBar* progressBar() const { return progress_; }

 private:
  QWidget* buildSettings();
  QWidget* buildSummary();
  QWidget* buildProgress();
  QWidget* buildResult();
  void refreshMappings();
  void showPage(Page page);
  void finished(const ExportResult& result);

  ExportBackend& backend_;
  std::vector<std::string> uids_;
  QStackedWidget* pages_ = nullptr;
  QComboBox* format_ = nullptr;
  QComboBox* condition_ = nullptr;
  QComboBox* mapping_ = nullptr;
  QDoubleSpinBox* fps_ = nullptr;
  QComboBox* image_size_ = nullptr;
  QComboBox* rotation_ = nullptr;
  QComboBox* frame_ = nullptr;
  QComboBox* act_images_ = nullptr;  // shown for ACT only
  QLineEdit* destination_ = nullptr;
  QLabel* message_ = nullptr;
  QLabel* summary_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* progress_text_ = nullptr;
  QPushButton* cancel_ = nullptr;
  QLabel* result_ = nullptr;
  std::shared_ptr<bool> alive_;  // callbacks after the dialog closed see false
};

}  // namespace seedumi
