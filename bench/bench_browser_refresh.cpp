// What one refresh of the episode browser costs as the catalog grows: the
// first load (every row and every replay's source), a periodic refresh with
// nothing new, one after a single label change, and a free-text filter.
// Prints JSON. Usage: bench_browser_refresh [episodes...] (default 1000 10000)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <QApplication>

#include "app/studio/catalog_episode_backend.hpp"
#include "core/catalog/catalog.hpp"
#include "widgets/browser/episode_filter_proxy.hpp"
#include "widgets/browser/episode_table_model.hpp"

using namespace seedumi;

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

template <typename F>
double median_ms(int runs, F&& f) {
  std::vector<double> v;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f(i);
    v.push_back(ms_since(t0));
  }
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void populate(Catalog& c, int n) {
  const TimeNs t0 = 1'780'000'000'000'000'000;
  std::string last_human;
  for (int i = 0; i < n; ++i) {
    EpisodeRecord e;
    e.uid = "ep-" + std::to_string(i);
    // Every tenth episode replays the one before it on the robot.
    e.kind = (i % 10 == 9) ? EpisodeKind::RobotReplay : EpisodeKind::HumanDemo;
    e.task = "screw_driving";
    e.operator_name = i % 2 ? "alice" : "bob";
    e.started_ns = t0 + TimeNs(i) * 20'000'000'000;
    e.notes = i % 7 ? "" : "thumb slipped";
    c.begin_episode(e);
    c.finish_episode(e.uid, EpisodeStatus::Complete, e.started_ns + 10'000'000'000,
                     "episodes/" + e.uid);
    if (e.kind == EpisodeKind::RobotReplay)
      c.link_replay(last_human, e.uid, "map-1");
    else
      last_human = e.uid;
  }
}

}  // namespace

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  std::vector<int> sizes;
  for (int i = 1; i < argc; ++i) sizes.push_back(std::atoi(argv[i]));
  if (sizes.empty()) sizes = {1000, 10000};
  std::printf("[\n");
  for (std::size_t s = 0; s < sizes.size(); ++s) {
    const int n = sizes[s];
    const auto dir =
        std::filesystem::temp_directory_path() / ("seedumi-bench-browser-" + std::to_string(n));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    Catalog catalog(dir / "catalog.sqlite");
    populate(catalog, n);
    CatalogEpisodeBackend backend(catalog);
    EpisodeTableModel model;
    EpisodeFilterProxy proxy;
    proxy.setSourceModel(&model);
    proxy.sort(EpisodeTableModel::kStarted, Qt::DescendingOrder);

    auto t0 = std::chrono::steady_clock::now();
    model.reload(backend);
    const double first_ms = ms_since(t0);
    const double idle_ms = median_ms(9, [&](int) { model.reload(backend); });
    const double one_change_ms = median_ms(9, [&](int i) {
      catalog.set_success("ep-" + std::to_string(i), i % 2 == 0);
      model.reload(backend);
    });
    const double filter_ms = median_ms(9, [&](int i) {
      BrowserFilter f;
      f.text = i % 2 ? "slipped" : "alice";
      proxy.setFilter(f);
    });
    std::printf(
        "  {\"episodes\": %d, \"first_load_ms\": %.1f, \"refresh_unchanged_ms\": %.2f, "
        "\"refresh_one_label_ms\": %.2f, \"text_filter_ms\": %.2f, \"shown\": %d}%s\n",
        n, first_ms, idle_ms, one_change_ms, filter_ms, proxy.rowCount(),
        s + 1 < sizes.size() ? "," : "");
    std::filesystem::remove_all(dir);
  }
  std::printf("]\n");
  return 0;
}
