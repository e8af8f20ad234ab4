#pragma once
// "New campaign…": the definition form of an evaluation campaign (docs/EVALUATION.md). Tasks,
// backbones and conditions span the matrix; each cell of it gets its policy (ws://HOST:PORT,
// a TorchScript file or replay:UID) and the dataset whose contract the policy was trained on.
// The form writes the same JSON a campaign file holds, and the backend checks and stores it, so
// a form and a file can never be read two ways.
#include <map>
#include <string>
#include <tuple>

#include <QDialog>

#include "widgets/eval/eval_backend.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QSpinBox;
class QTableWidget;

namespace seedumi {

class CampaignDialog : public QDialog {
  Q_OBJECT
 public:
  // The backend must outlive the dialog.
  explicit CampaignDialog(EvalBackend& backend, QWidget* parent = nullptr);

  // The definition the form describes now (cells with an empty policy are left out, so the
  // backend names them as missing).
  std::string campaignJson() const;
  // Checks and stores the definition; false with the reason shown. On success accepts.
  bool submit();
  // The stored campaign's name (after submit()).
  const std::string& definedName() const { return defined_; }

  QLineEdit* nameEdit() const { return name_; }
  QCheckBox* taskBox(const std::string& task) const;
  QLineEdit* backbonesEdit() const { return backbones_; }
  QCheckBox* conditionBox(ExportCondition condition) const;
  QComboBox* mappingBox(ExportCondition condition) const;
  QSpinBox* rolloutsSpin() const { return rollouts_; }
  QDoubleSpinBox* durationSpin() const { return duration_; }
  QTableWidget* cellsTable() const { return cells_; }
  QLabel* messageLabel() const { return message_; }
  // Sets a cell's policy (and dataset) in the table; false when the cell is not in the matrix.
  bool setCellPolicy(const std::string& task, const std::string& backbone,
                     ExportCondition condition, const std::string& policy,
                     const std::string& dataset = {});

 private:
  using CellKey = std::tuple<std::string, std::string, std::string>;  // task, backbone, condition
  struct CellEntry {
    std::string policy;
    std::string dataset;
  };
  std::vector<std::string> selectedTasks() const;
  std::vector<std::string> selectedBackbones() const;
  std::vector<ExportCondition> selectedConditions() const;
  void rememberCells();
  void rebuildCells();

  EvalBackend& backend_;
  EvalChoices choices_;
  QLineEdit* name_ = nullptr;
  std::map<std::string, QCheckBox*> tasks_;
  QLineEdit* backbones_ = nullptr;
  std::map<ExportCondition, QCheckBox*> conditions_;
  std::map<ExportCondition, QComboBox*> mappings_;
  QSpinBox* rollouts_ = nullptr;
  QSpinBox* seed_ = nullptr;
  QDoubleSpinBox* duration_ = nullptr;
  QComboBox* execution_ = nullptr;
  QTableWidget* cells_ = nullptr;
  QLabel* message_ = nullptr;
  std::map<CellKey, CellEntry> entered_;
  std::string defined_;
};

}  // namespace seedumi
