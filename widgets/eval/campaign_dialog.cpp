#include "widgets/eval/campaign_dialog.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>
#include <nlohmann/json.hpp>

#include "core/errors.hpp"

namespace seedumi {
namespace {

constexpr int kTaskCol = 0, kBackboneCol = 1, kConditionCol = 2, kPolicyCol = 3, kDatasetCol = 4;
const ExportCondition kConditions[] = {ExportCondition::T, ExportCondition::PMinus,
                                       ExportCondition::PPlus};

std::string condition_text(ExportCondition c) {
  return std::string(export_condition_name(c));
}

QTableWidgetItem* fixed_item(const std::string& text) {
  auto* it = new QTableWidgetItem(QString::fromStdString(text));
  it->setFlags(Qt::ItemIsEnabled);
  return it;
}

}  // namespace

CampaignDialog::CampaignDialog(EvalBackend& backend, QWidget* parent)
    : QDialog(parent), backend_(backend), choices_(backend.choices()) {
  setWindowTitle(tr("New evaluation campaign"));
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  name_ = new QLineEdit(this);
  name_->setObjectName("campaign_name");
  name_->setPlaceholderText(tr("e.g. table1-sim"));
  form->addRow(tr("Name:"), name_);
  auto* task_row = new QHBoxLayout;
  for (const std::string& task : choices_.tasks) {
    auto* box = new QCheckBox(QString::fromStdString(task), this);
    box->setChecked(true);
    tasks_[task] = box;
    task_row->addWidget(box);
    connect(box, &QCheckBox::toggled, this, [this] { rebuildCells(); });
  }
  task_row->addStretch(1);
  form->addRow(tr("Tasks:"), task_row);
  backbones_ = new QLineEdit(QStringLiteral("act"), this);
  backbones_->setObjectName("campaign_backbones");
  backbones_->setToolTip(tr("comma-separated, e.g. act, diffusion_policy, pi05"));
  form->addRow(tr("Backbones:"), backbones_);
  connect(backbones_, &QLineEdit::editingFinished, this, [this] { rebuildCells(); });
  for (const ExportCondition c : kConditions) {
    auto* row = new QHBoxLayout;
    auto* box = new QCheckBox(QString::fromStdString(condition_text(c)), this);
    box->setChecked(true);
    conditions_[c] = box;
    row->addWidget(box);
    connect(box, &QCheckBox::toggled, this, [this] { rebuildCells(); });
    if (c != ExportCondition::T) {
      auto* mapping = new QComboBox(this);
      const auto& list =
          c == ExportCondition::PPlus ? choices_.p_plus_mappings : choices_.p_minus_mappings;
      for (const auto& [uid, label] : list)
        mapping->addItem(QString::fromStdString(label), QString::fromStdString(uid));
      if (list.empty()) mapping->addItem(tr("no mapping of this kind in the catalog"), QString());
      mapping->setToolTip(tr("the mapping the condition's training data went through"));
      mappings_[c] = mapping;
      row->addWidget(mapping, 1);
    } else {
      row->addWidget(new QLabel(tr("teleoperation demos (no mapping)"), this), 1);
    }
    form->addRow(tr("Condition:"), row);
  }
  rollouts_ = new QSpinBox(this);
  rollouts_->setRange(1, 500);
  rollouts_->setValue(20);
  form->addRow(tr("Rollouts per cell:"), rollouts_);
  seed_ = new QSpinBox(this);
  seed_->setRange(1, 1'000'000);
  seed_->setValue(1);
  form->addRow(tr("Seed (start poses):"), seed_);
  duration_ = new QDoubleSpinBox(this);
  duration_->setRange(0.5, 600.0);
  duration_->setValue(10.0);
  duration_->setSuffix(tr(" s"));
  form->addRow(tr("Rollout length:"), duration_);
  execution_ = new QComboBox(this);
  execution_->addItem(tr("receding horizon (8 steps of each chunk)"), QStringLiteral("receding"));
  execution_->addItem(tr("temporal ensemble (ACT)"), QStringLiteral("ensemble"));
  form->addRow(tr("Chunk execution:"), execution_);
  layout->addLayout(form);

  layout->addWidget(new QLabel(tr("Each cell's policy: ws://HOST:PORT, a TorchScript file (.pt) or "
                                  "replay:EPISODE_UID; and its training dataset (for the "
                                  "observation contract)."),
                               this));
  cells_ = new QTableWidget(0, 5, this);
  cells_->setObjectName("campaign_cells");
  cells_->setHorizontalHeaderLabels(
      {tr("task"), tr("backbone"), tr("condition"), tr("policy"), tr("dataset")});
  cells_->horizontalHeader()->setSectionResizeMode(kPolicyCol, QHeaderView::Stretch);
  cells_->horizontalHeader()->setSectionResizeMode(kDatasetCol, QHeaderView::Stretch);
  cells_->verticalHeader()->setVisible(false);
  layout->addWidget(cells_, 1);
  message_ = new QLabel(this);
  message_->setObjectName("campaign_message");
  message_->setWordWrap(true);
  message_->setStyleSheet(QStringLiteral("color: #b00020;"));
  layout->addWidget(message_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  buttons->button(QDialogButtonBox::Ok)->setText(tr("Create campaign"));
  layout->addWidget(buttons);
  connect(buttons, &QDialogButtonBox::accepted, this, [this] { submit(); });
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  rebuildCells();
  resize(860, 640);
}

QCheckBox* CampaignDialog::taskBox(const std::string& task) const {
  const auto it = tasks_.find(task);
  return it == tasks_.end() ? nullptr : it->second;
}

QCheckBox* CampaignDialog::conditionBox(ExportCondition condition) const {
  return conditions_.at(condition);
}

QComboBox* CampaignDialog::mappingBox(ExportCondition condition) const {
  const auto it = mappings_.find(condition);
  return it == mappings_.end() ? nullptr : it->second;
}

std::vector<std::string> CampaignDialog::selectedTasks() const {
  std::vector<std::string> out;
  for (const std::string& task : choices_.tasks)
    if (tasks_.at(task)->isChecked()) out.push_back(task);
  return out;
}

std::vector<std::string> CampaignDialog::selectedBackbones() const {
  std::vector<std::string> out;
  for (const QString& part : backbones_->text().split(',', Qt::SkipEmptyParts)) {
    const std::string name = part.trimmed().toStdString();
    if (!name.empty() && std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
  }
  return out;
}

std::vector<ExportCondition> CampaignDialog::selectedConditions() const {
  std::vector<ExportCondition> out;
  for (const ExportCondition c : kConditions)
    if (conditions_.at(c)->isChecked()) out.push_back(c);
  return out;
}

// What was typed into the table survives a change of the matrix (by task, backbone, condition).
void CampaignDialog::rememberCells() {
  for (int r = 0; r < cells_->rowCount(); ++r) {
    const auto text = [&](int col) {
      const QTableWidgetItem* it = cells_->item(r, col);
      return it ? it->text().trimmed().toStdString() : std::string();
    };
    entered_[{text(kTaskCol), text(kBackboneCol), text(kConditionCol)}] = {text(kPolicyCol),
                                                                           text(kDatasetCol)};
  }
}

void CampaignDialog::rebuildCells() {
  rememberCells();
  cells_->setRowCount(0);
  for (const std::string& task : selectedTasks())
    for (const std::string& backbone : selectedBackbones())
      for (const ExportCondition c : selectedConditions()) {
        const int r = cells_->rowCount();
        cells_->insertRow(r);
        cells_->setItem(r, kTaskCol, fixed_item(task));
        cells_->setItem(r, kBackboneCol, fixed_item(backbone));
        cells_->setItem(r, kConditionCol, fixed_item(condition_text(c)));
        const auto it = entered_.find({task, backbone, condition_text(c)});
        cells_->setItem(
            r, kPolicyCol,
            new QTableWidgetItem(it == entered_.end() ? QString()
                                                      : QString::fromStdString(it->second.policy)));
        cells_->setItem(r, kDatasetCol,
                        new QTableWidgetItem(it == entered_.end()
                                                 ? QString()
                                                 : QString::fromStdString(it->second.dataset)));
      }
}

bool CampaignDialog::setCellPolicy(const std::string& task, const std::string& backbone,
                                   ExportCondition condition, const std::string& policy,
                                   const std::string& dataset) {
  for (int r = 0; r < cells_->rowCount(); ++r)
    if (cells_->item(r, kTaskCol)->text().toStdString() == task &&
        cells_->item(r, kBackboneCol)->text().toStdString() == backbone &&
        cells_->item(r, kConditionCol)->text().toStdString() == condition_text(condition)) {
      cells_->item(r, kPolicyCol)->setText(QString::fromStdString(policy));
      cells_->item(r, kDatasetCol)->setText(QString::fromStdString(dataset));
      return true;
    }
  return false;
}

std::string CampaignDialog::campaignJson() const {
  nlohmann::json j;
  j["name"] = name_->text().trimmed().toStdString();
  j["tasks"] = selectedTasks();
  j["backbones"] = selectedBackbones();
  j["conditions"] = nlohmann::json::array();
  for (const ExportCondition c : selectedConditions()) {
    nlohmann::json cj = {{"condition", condition_text(c)}};
    if (const QComboBox* m = mappingBox(c))
      cj["mapping"] = m->currentData().toString().toStdString();
    j["conditions"].push_back(cj);
  }
  j["rollouts_per_cell"] = rollouts_->value();
  j["seed"] = seed_->value();
  j["duration_s"] = duration_->value();
  j["execution"] = {{"mode", execution_->currentData().toString().toStdString()}};
  j["cells"] = nlohmann::json::array();
  for (int r = 0; r < cells_->rowCount(); ++r) {
    const std::string policy = cells_->item(r, kPolicyCol)->text().trimmed().toStdString();
    if (policy.empty()) continue;
    nlohmann::json cell = {{"task", cells_->item(r, kTaskCol)->text().toStdString()},
                           {"backbone", cells_->item(r, kBackboneCol)->text().toStdString()},
                           {"condition", cells_->item(r, kConditionCol)->text().toStdString()},
                           {"policy", policy}};
    const std::string dataset = cells_->item(r, kDatasetCol)->text().trimmed().toStdString();
    if (!dataset.empty()) cell["dataset"] = dataset;
    j["cells"].push_back(cell);
  }
  return j.dump(2);
}

bool CampaignDialog::submit() {
  message_->clear();
  try {
    defined_ = backend_.define(campaignJson(), QDir::currentPath().toStdString());
  } catch (const Error& e) {
    message_->setText(QString::fromStdString(e.what()));
    return false;
  }
  accept();
  return true;
}

}  // namespace seedumi
