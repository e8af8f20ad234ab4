// Writes the review screen for the docs: a human demo with a robot replay in
// the catalog, trimmed, the playhead in a grasp, recorded through the real
// recorder into a temporary data root. Not a test; run by hand:
//   QT_QPA_PLATFORM=offscreen build/tests/widgets/review/review_screenshot FILE.png
#include <iostream>

#include <QApplication>
#include <QPixmap>

#include "core/review/review_catalog.hpp"
#include "drivers/synthetic/noisy_frame.hpp"
#include "tests/core/review_test_episode.hpp"
#include "tests/core/temp_dir.hpp"
#include "widgets/review/review_panel.hpp"

using namespace seedumi;

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  if (argc != 2) {
    std::cerr << "usage: review_screenshot FILE.png\n";
    return 2;
  }
  constexpr TimeNs kMs = 1'000'000;
  test::TempDir dir("seedumi-review-shot");
  test::ReviewDataRoot root(dir.path(), 400);
  std::uint64_t rng = 0x2545f4914f6cdd1dull;
  const auto noisy = [&rng](std::uint8_t* bgr, int w, int h, std::int64_t, double t_s) {
    draw_noisy_frame(bgr, w, h, t_s, 6, rng);
  };
  const std::string human =
      root.record(24.0, EpisodeKind::HumanDemo, {3'000 * kMs, 11'000 * kMs}, noisy);
  const std::string replay = root.record(24.0, EpisodeKind::RobotReplay, {}, noisy);
  root.catalog().link_replay(human, replay, "");
  CatalogReview catalog(root.catalog(), root.path());

  ReviewPanel panel(&catalog);
  panel.resize(1280, 800);
  panel.show();
  if (!panel.openEpisode(QString::fromStdString(human))) {
    std::cerr << panel.message().toStdString() << "\n";
    return 1;
  }
  panel.seek(2'000 * kMs);
  panel.setInAtPlayhead();
  panel.seek(21'500 * kMs);
  panel.setOutAtPlayhead();
  panel.seek(14'000 * kMs);  // in a grasp: the robot falls short of the human
  app.processEvents();
  if (!panel.grab().save(QString::fromLocal8Bit(argv[1]), "PNG")) {
    std::cerr << "cannot write " << argv[1] << "\n";
    return 1;
  }
  const auto rec = root.catalog().get_episode(human);
  std::cout << "wrote " << argv[1] << "  trim " << *rec->trim_in_ns << " .. " << *rec->trim_out_ns
            << " ns\n";
  return 0;
}
