#include "app/pipelines/eval/eval_charts.hpp"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "core/errors.hpp"

namespace seedumi {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kInk(30, 30, 30);
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kGrid(170, 170, 170);
const cv::Scalar kUnrated(225, 225, 225);

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// Text centred on `centre`, scale in Hershey units.
void centred(cv::Mat& img, const std::string& text, cv::Point centre, double scale,
             const cv::Scalar& colour, int thickness = 1) {
  int base = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, thickness, &base);
  cv::putText(img, text, {centre.x - size.width / 2, centre.y + size.height / 2}, kFont, scale,
              colour, thickness, cv::LINE_AA);
}

void left(cv::Mat& img, const std::string& text, cv::Point at, double scale,
          const cv::Scalar& colour = kInk, int thickness = 1) {
  cv::putText(img, text, at, kFont, scale, colour, thickness, cv::LINE_AA);
}

// Red (0) through yellow to green (1), in BGR, light enough for dark text.
cv::Scalar rate_colour(double rate) {
  const double r = std::clamp(rate, 0.0, 1.0);
  const double red = r < 0.5 ? 1.0 : 1.0 - (r - 0.5) * 2.0;
  const double green = r < 0.5 ? r * 2.0 : 1.0;
  return {110 + 40 * (1 - r), 110 + 145 * green, 110 + 145 * red};
}

void save(const cv::Mat& img, const std::filesystem::path& file) {
  bool ok = false;
  try {
    ok = cv::imwrite(file.string(), img);
  } catch (const cv::Exception& e) {
    throw IoError("cannot write " + file.string() + ": " + e.what());
  }
  if (!ok) throw IoError("cannot write " + file.string());
}

struct Layout {
  int label_w = 230;
  int cell_w = 190;
  int cell_h = 92;
  int title_h = 70;
  int header_h = 56;
  int legend_h = 60;
};

void draw_cell(cv::Mat& img, const CellResult& c, cv::Rect box) {
  cv::rectangle(img, box, c.rate ? rate_colour(*c.rate) : kUnrated, cv::FILLED);
  cv::rectangle(img, box, kGrid, 1);
  const int cx = box.x + box.width / 2;
  if (c.rate) {
    centred(img,
            fixed(*c.rate, 2) + "  (" + std::to_string(c.successes) + "/" +
                std::to_string(c.labelled()) + ")",
            {cx, box.y + 24}, 0.62, kInk, 2);
    centred(img, "[" + fixed(c.interval.low, 2) + ", " + fixed(c.interval.high, 2) + "]",
            {cx, box.y + 50}, 0.52, kInk);
  } else {
    centred(img, "no labels", {cx, box.y + 30}, 0.55, kInk);
  }
  std::string foot = std::to_string(c.done) + "/" + std::to_string(c.planned) + " done";
  if (c.unlabelled > 0) foot += ", " + std::to_string(c.unlabelled) + " unlab.";
  centred(img, foot, {cx, box.y + 75}, 0.45, kInk);
}

void draw_mean(cv::Mat& img, const ReportMean& m, cv::Rect box) {
  cv::rectangle(img, box, m.rate ? rate_colour(*m.rate) : kUnrated, cv::FILLED);
  cv::rectangle(img, box, kGrid, 1);
  centred(img, m.rate ? fixed(*m.rate, 2) : "-", {box.x + box.width / 2, box.y + box.height / 2},
          0.65, kInk, 2);
}

}  // namespace

void write_report_png(const EvalReport& r, const std::filesystem::path& file) {
  const Layout l;
  const int columns = static_cast<int>(r.backbones.size() * r.conditions.size());
  const int rows = static_cast<int>(r.tasks.size());
  const int mean_w = 120;
  const int width = std::max(640, l.label_w + columns * l.cell_w + mean_w + 20);
  const int height = l.title_h + l.header_h + (rows + 1) * l.cell_h + l.legend_h;
  cv::Mat img(height, width, CV_8UC3, kWhite);
  left(img, "Campaign " + r.campaign + ": success rate (successes/labelled)", {14, 30}, 0.75, kInk,
       2);
  left(img,
       std::to_string(r.done) + " of " + std::to_string(r.planned) +
           " rollouts done; brackets: Wilson 95 % interval",
       {14, 56}, 0.55);
  const int top = l.title_h;
  int col = 0;
  for (const auto& b : r.backbones)
    for (const auto c : r.conditions) {
      const cv::Rect box(l.label_w + col * l.cell_w, top, l.cell_w, l.header_h);
      cv::rectangle(img, box, kGrid, 1);
      centred(img, b + "  " + std::string(export_condition_name(c)),
              {box.x + box.width / 2, box.y + box.height / 2}, 0.62, kInk, 2);
      ++col;
    }
  const cv::Rect mean_head(l.label_w + columns * l.cell_w, top, mean_w, l.header_h);
  cv::rectangle(img, mean_head, kGrid, 1);
  centred(img, "task mean", {mean_head.x + mean_w / 2, top + l.header_h / 2}, 0.55, kInk, 2);
  for (int t = 0; t < rows; ++t) {
    const int y = top + l.header_h + t * l.cell_h;
    left(img, r.tasks[static_cast<std::size_t>(t)], {12, y + l.cell_h / 2 + 7}, 0.6, kInk, 2);
    col = 0;
    for (const auto& b : r.backbones)
      for (const auto c : r.conditions) {
        draw_cell(img, r.cell(r.tasks[static_cast<std::size_t>(t)], b, c),
                  {l.label_w + col * l.cell_w, y, l.cell_w, l.cell_h});
        ++col;
      }
    draw_mean(img, r.task_means[static_cast<std::size_t>(t)],
              {l.label_w + columns * l.cell_w, y, mean_w, l.cell_h});
  }
  // The condition means under their columns.
  const int y = top + l.header_h + rows * l.cell_h;
  left(img, "condition mean", {12, y + l.cell_h / 2 + 7}, 0.6, kInk, 2);
  col = 0;
  for (std::size_t b = 0; b < r.backbones.size(); ++b)
    for (std::size_t c = 0; c < r.conditions.size(); ++c) {
      draw_mean(img, r.condition_means[c], {l.label_w + col * l.cell_w, y, l.cell_w, l.cell_h});
      ++col;
    }
  // Legend: the colour scale.
  const int ly = y + l.cell_h + 18;
  left(img, "0", {14, ly + 22}, 0.5);
  for (int i = 0; i <= 100; ++i)
    cv::rectangle(img, {30 + i * 3, ly + 8, 3, 18}, rate_colour(i / 100.0), cv::FILLED);
  left(img, "1  success rate   (grey: no labelled rollout yet)", {340, ly + 22}, 0.5);
  save(img, file);
}

void write_efficiency_png(const EfficiencyReport& r, const std::filesystem::path& file) {
  struct Bar {
    std::string label;
    std::optional<double> value;
    cv::Scalar colour;
  };
  std::vector<Bar> bars{{"Teleoperation (T)", r.methods[1].successes_per_window, {80, 80, 200}},
                        {"SEED-UMI", r.methods[0].successes_per_window, {190, 130, 40}}};
  if (r.normalised_seed_umi_per_window)
    bars.push_back({"SEED-UMI, normalised", r.normalised_seed_umi_per_window, {90, 170, 60}});
  double top_value = 1.0;
  for (const auto& b : bars) top_value = std::max(top_value, b.value.value_or(0.0));
  top_value *= 1.15;
  const int width = 760, height = 520, plot_top = 90, plot_bottom = 430, plot_left = 90;
  cv::Mat img(height, width, CV_8UC3, kWhite);
  left(img, "Successful demos per 30 min of collection", {14, 32}, 0.8, kInk, 2);
  std::string ratios =
      "raw ratio SEED-UMI / T: " + (r.raw_ratio ? fixed(*r.raw_ratio, 2) + "x" : "-");
  if (r.policy)
    ratios += "    success-normalised: " +
              (r.normalised_ratio ? fixed(*r.normalised_ratio, 2) + "x" : "-");
  left(img, ratios, {14, 62}, 0.58);
  cv::line(img, {plot_left, plot_top}, {plot_left, plot_bottom}, kInk, 2);
  cv::line(img, {plot_left, plot_bottom}, {width - 30, plot_bottom}, kInk, 2);
  for (int i = 0; i <= 4; ++i) {
    const double v = top_value * i / 4.0;
    const int y = plot_bottom - static_cast<int>((plot_bottom - plot_top) * i / 4.0);
    cv::line(img, {plot_left - 5, y}, {width - 30, y}, i == 0 ? kInk : cv::Scalar(225, 225, 225));
    left(img, fixed(v, v < 10 ? 1 : 0), {20, y + 6}, 0.5);
  }
  const int slot = (width - 30 - plot_left) / static_cast<int>(bars.size());
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const int cx = plot_left + slot * static_cast<int>(i) + slot / 2;
    const double v = bars[i].value.value_or(0.0);
    const int h = static_cast<int>((plot_bottom - plot_top) * v / top_value);
    cv::rectangle(img, {cx - slot / 4, plot_bottom - h, slot / 2, h}, bars[i].colour, cv::FILLED);
    centred(img, bars[i].value ? fixed(v, 1) : "no data", {cx, plot_bottom - h - 16}, 0.65, kInk,
            2);
    centred(img, bars[i].label, {cx, plot_bottom + 24}, 0.55, kInk, 1);
  }
  if (r.policy)
    centred(img,
            "normalised by rollout success of P+ / T in campaign " + r.policy->campaign + " (" +
                (r.policy->p_plus ? fixed(*r.policy->p_plus, 2) : "-") + " / " +
                (r.policy->t ? fixed(*r.policy->t, 2) : "-") + ")",
            {width / 2, plot_bottom + 62}, 0.5, kInk);
  save(img, file);
}

}  // namespace seedumi
