#pragma once
// The Export dialog's backend over the export pipeline (app/pipelines/export): mappings and
// the summary come from the session's catalog on the GUI thread; the export itself runs on a
// worker thread with its own catalog connection, and every callback is queued back to the GUI
// thread. Destroying the backend cancels an export in progress and waits for it (nothing is
// left under the destination).
#include <QObject>
#include <thread>

#include "core/catalog/catalog.hpp"
#include "core/jobs/cancel_token.hpp"
#include "core/storage/data_root.hpp"
#include "widgets/export/export_backend.hpp"

namespace seedumi::studio {

class StudioExportBackend final : public QObject, public ExportBackend {
  Q_OBJECT
 public:
  StudioExportBackend(DataRoot root, const Catalog& gui_catalog, QObject* parent = nullptr);
  ~StudioExportBackend() override;

  std::vector<ExportMappingChoice> mappings(ExportCondition condition) const override;
  ExportSummary summarize(const ExportRequest& request) override;
  bool start(const ExportRequest& request, ProgressFn progress, FinishedFn finished) override;
  void cancel() override { cancel_.cancel(); }
  bool busy() const override { return busy_; }

 private:
  DataRoot root_;
  const Catalog& gui_catalog_;
  CancelSource cancel_;
  bool busy_ = false;  // GUI thread only
  std::thread worker_;
};

}  // namespace seedumi::studio
