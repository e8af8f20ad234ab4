#include "app/studio/studio_export_backend.hpp"

#include <QMetaObject>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/pipelines/export/dataset_export.hpp"
#include "core/errors.hpp"

namespace seedumi::studio {
namespace {

DatasetExportOptions options_of(const ExportRequest& r) {
  DatasetExportOptions o;
  o.format = r.format;
  o.condition = r.condition;
  o.mapping_uid = r.mapping_uid;
  o.selection.uids = r.uids;
  o.sample = r.sample;
  o.act_images = r.act_images;
  o.out = r.out;
  return o;
}

// "P+ free 0.0101 rad, contact 0.0103 rad" from a mapping row's metrics, when it has them.
std::string summary_of(const MappingRecord& m) {
  const auto j = nlohmann::json::parse(m.metrics_json, nullptr, false);
  if (j.is_object() && j.contains("mappings") && j["mappings"].contains("p_plus")) {
    const auto& p = j["mappings"]["p_plus"];
    char buf[128];
    std::snprintf(buf, sizeof buf, "held-out P+ free %.4f rad, contact %.4f rad",
                  p.value("free_rmse_rad", 0.0), p.value("contact_rmse_rad", 0.0));
    return buf;
  }
  if (j.is_object() && j.contains("f0_val_loss"))
    return "fitted on babbling, validation loss " + std::to_string(j["f0_val_loss"].get<double>());
  return m.notes.empty() ? m.kind : m.notes;
}

}  // namespace

StudioExportBackend::StudioExportBackend(DataRoot root, const Catalog& gui_catalog, QObject* parent)
    : QObject(parent), root_(std::move(root)), gui_catalog_(gui_catalog) {}

StudioExportBackend::~StudioExportBackend() {
  cancel_.cancel();
  if (worker_.joinable()) worker_.join();
}

std::vector<ExportMappingChoice> StudioExportBackend::mappings(ExportCondition condition) const {
  std::vector<ExportMappingChoice> out;
  if (condition == ExportCondition::T) return out;
  const std::string kind = condition == ExportCondition::PMinus ? "p_minus" : "p_plus";
  for (const MappingRecord& m : gui_catalog_.mappings()) {
    if (m.kind != kind || m.validation != MappingValidation::Passed ||
        m.status == MappingStatus::Rejected)
      continue;
    out.push_back({m.uid, m.kind, summary_of(m)});
  }
  return out;
}

ExportSummary StudioExportBackend::summarize(const ExportRequest& request) {
  const ExportPlanReport plan = plan_export(root_, gui_catalog_, options_of(request));
  ExportSummary s;
  s.episodes = plan.episodes.size();
  s.frames = plan.frames;
  s.duration_s = plan.duration_s;
  s.estimated_bytes = plan.estimated_bytes;
  for (const auto& k : plan.skipped) s.skipped.push_back(k.uid + ": " + k.reason);
  return s;
}

bool StudioExportBackend::start(const ExportRequest& request, ProgressFn progress,
                                FinishedFn finished) {
  if (busy_) return false;
  if (worker_.joinable()) worker_.join();  // the last export said finished already
  busy_ = true;
  cancel_.reset();
  auto on_progress = std::make_shared<ProgressFn>(std::move(progress));
  auto on_finished = std::make_shared<FinishedFn>(std::move(finished));
  worker_ = std::thread([this, options = options_of(request), on_progress, on_finished] {
    ExportResult result;
    result.path = options.out;
    try {
      Catalog catalog(root_.catalog_path());  // a catalog belongs to one thread
      const DatasetExportReport r = export_dataset(
          root_, catalog, options,
          [this, on_progress](const ExportProgress& p) {
            const ExportRunProgress rp{p.episodes_done, p.episodes_total, p.frames_done,
                                       p.frames_total, p.eta_s};
            QMetaObject::invokeMethod(
                this,
                [on_progress, rp] {
                  if (*on_progress) (*on_progress)(rp);
                },
                Qt::QueuedConnection);
          },
          cancel_.token());
      result.outcome =
          r.status == ExportStatus::Complete ? ExportOutcome::Written : ExportOutcome::Cancelled;
      result.path = r.path;
      result.episodes = r.episodes.size();
      result.frames = r.frames;
      result.bytes = r.bytes;
      for (const auto& k : r.skipped) result.skipped.push_back(k.uid + ": " + k.reason);
    } catch (const std::exception& e) {
      result.outcome = ExportOutcome::Failed;
      result.error = e.what();
    }
    QMetaObject::invokeMethod(
        this,
        [this, on_finished, result] {
          busy_ = false;
          if (*on_finished) (*on_finished)(result);
        },
        Qt::QueuedConnection);
  });
  return true;
}

}  // namespace seedumi::studio
