// The review panel's open on a recorded episode, as the reviewer sees it:
// ReviewPanel::openEpisode (ReviewEpisode::open, catalog trim and replays,
// discrepancy over the whole episode, the first frame decoded, the traces
// pulled) and then one full render of the panel (QWidget::grab), i.e. until
// the first frame and the traces are on screen. Uses the episode bench_review
// recorded (run that first with --keep):
//   QT_QPA_PLATFORM=offscreen build/bench/bench_review_panel --data DIR [--opens 5]
#include <algorithm>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <QApplication>
#include <QPixmap>

#include "core/catalog/catalog.hpp"
#include "core/errors.hpp"
#include "core/review/review_catalog.hpp"
#include "core/storage/episode_store.hpp"
#include "widgets/review/review_panel.hpp"

using namespace seedumi;
namespace fs = std::filesystem;

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

nlohmann::json stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return v.empty() ? 0.0 : v[std::min(v.size() - 1, std::size_t(q * double(v.size())))];
  };
  return {{"count", v.size()},
          {"median", at(0.5)},
          {"p95", at(0.95)},
          {"max", v.empty() ? 0.0 : v.back()}};
}

}  // namespace

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  fs::path data;
  int opens = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 < argc && a == "--data")
      data = argv[++i];
    else if (i + 1 < argc && a == "--opens")
      opens = std::max(1, std::stoi(argv[++i]));
    else {
      std::cerr << "bench_review_panel: unknown option " << a << "\n";
      return 2;
    }
  }
  if (data.empty()) {
    std::cerr << "bench_review_panel: --data DIR is required (a data root bench_review kept)\n";
    return 2;
  }
  try {
    const DataRoot root(data);
    Catalog catalog(root.catalog_path());
    CatalogReview review(catalog, data);
    const auto listed = review.reviewable_episodes();
    if (listed.empty()) throw ConfigError(data.string() + ": no episode with files to review");
    const QString uid = QString::fromStdString(listed.front().uid);

    ReviewPanel panel(&review);
    panel.resize(1280, 800);
    panel.show();
    QApplication::processEvents();
    std::vector<double> open_ms;
    std::vector<double> shown_ms;
    for (int i = 0; i < opens; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      if (!panel.openEpisode(uid)) throw IoError(panel.message().toStdString());
      open_ms.push_back(ms_since(t0));
      const QPixmap shot = panel.grab();  // every child painted: frame, traces, plot, timeline
      shown_ms.push_back(ms_since(t0));
      if (shot.isNull() || !panel.shownFrame()) throw FormatError("the panel shows no frame");
    }
    const nlohmann::json out{{"benchmark", "review_panel_open"},
                             {"episode", uid.toStdString()},
                             {"episode_seconds", double(panel.episode()->duration_ns()) * 1e-9},
                             {"open_episode_ms", stats(open_ms)},
                             {"first_frame_and_traces_shown_ms", stats(shown_ms)},
                             {"goal_ms", 500}};
    std::cout << out.dump(2) << std::endl;
    return 0;
  } catch (const Error& e) {
    std::cerr << "bench_review_panel: error: " << e.what() << "\n";
    return 1;
  }
}
