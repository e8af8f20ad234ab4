#include "app/pipelines/calibration/calibration_study_charts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "app/pipelines/calibration/calibration_study.hpp"
#include "core/errors.hpp"

namespace seedumi {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kInk(30, 30, 30);
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kFaint(225, 225, 225);
const cv::Scalar kContact(190, 110, 40);  // BGR
const cv::Scalar kFree(60, 170, 90);
const cv::Scalar kGoal(40, 40, 210);

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale,
          const cv::Scalar& colour = kInk, int thickness = 1) {
  cv::putText(img, s, at, kFont, scale, colour, thickness, cv::LINE_AA);
}

void centred(cv::Mat& img, const std::string& s, cv::Point centre, double scale,
             const cv::Scalar& colour = kInk, int thickness = 1) {
  int base = 0;
  const cv::Size size = cv::getTextSize(s, kFont, scale, thickness, &base);
  text(img, s, {centre.x - size.width / 2, centre.y + size.height / 2}, scale, colour, thickness);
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

// The plot's frame: ratio 0..top on the y axis, with gridlines, the 1.0 line and the goal.
struct Frame {
  int width = 900, height = 520, left = 80, right = 30, top = 90, bottom = 400;
  double y_max = 1.5;
  int y(double ratio) const {
    return bottom - static_cast<int>((bottom - top) * std::min(ratio, y_max) / y_max);
  }
};

double y_max_of(const std::vector<StudyRow>& rows) {
  double top = 1.2;
  for (const StudyRow& r : rows)
    for (const double v : {r.contact_ratio(), r.free_ratio()})
      if (std::isfinite(v)) top = std::max(top, v * 1.1);
  return std::min(top, 4.0);
}

void draw_axes(cv::Mat& img, const Frame& f, double goal) {
  for (int i = 0; i <= 6; ++i) {
    const double v = f.y_max * i / 6.0;
    cv::line(img, {f.left, f.y(v)}, {f.width - f.right, f.y(v)}, kFaint);
    text(img, fixed(v, 2), {18, f.y(v) + 5}, 0.45);
  }
  cv::line(img, {f.left, f.top}, {f.left, f.bottom}, kInk, 2);
  cv::line(img, {f.left, f.bottom}, {f.width - f.right, f.bottom}, kInk, 2);
  cv::line(img, {f.left, f.y(1.0)}, {f.width - f.right, f.y(1.0)}, kInk, 1, cv::LINE_AA);
  text(img, "1.0 = P-", {f.width - f.right - 80, f.y(1.0) - 6}, 0.45);
  cv::line(img, {f.left, f.y(goal)}, {f.width - f.right, f.y(goal)}, kGoal, 2, cv::LINE_AA);
  text(img, "goal " + fixed(goal, 1) + "x", {f.width - f.right - 90, f.y(goal) - 6}, 0.5, kGoal);
}

void legend(cv::Mat& img, const Frame& f) {
  const int y = f.height - 28;
  cv::rectangle(img, {f.left, y - 12, 18, 14}, kContact, cv::FILLED);
  text(img, "P+/P- under contact", {f.left + 26, y}, 0.5);
  cv::rectangle(img, {f.left + 250, y - 12, 18, 14}, kFree, cv::FILLED);
  text(img, "P+/P- in free space", {f.left + 276, y}, 0.5);
}

void bar(cv::Mat& img, const Frame& f, int x, int w, double ratio, const cv::Scalar& colour) {
  if (!std::isfinite(ratio)) return;
  cv::rectangle(img, cv::Point(x, f.y(ratio)), cv::Point(x + w, f.bottom), colour, cv::FILLED);
  centred(img, fixed(ratio, 2), {x + w / 2, f.y(ratio) - 12}, 0.45);
}

void draw_bars(cv::Mat& img, const Frame& f, const std::vector<StudyRow>& rows) {
  const int n = std::max<int>(1, static_cast<int>(rows.size()));
  const int slot = (f.width - f.left - f.right) / n;
  const int w = std::min(60, slot / 3);
  for (int i = 0; i < static_cast<int>(rows.size()); ++i) {
    const StudyRow& r = rows[static_cast<std::size_t>(i)];
    const int cx = f.left + slot * i + slot / 2;
    bar(img, f, cx - w - 2, w, r.contact_ratio(), kContact);
    bar(img, f, cx + 2, w, r.free_ratio(), kFree);
    centred(img, r.object, {cx, f.bottom + 20}, 0.45);
    centred(img, r.goal_met() ? "goal met" : "goal missed", {cx, f.bottom + 42}, 0.45,
            r.goal_met() ? kInk : kGoal);
  }
}

// x: paired demos on a log scale; one polyline per ratio.
void draw_curve(cv::Mat& img, const Frame& f, const std::vector<StudyRow>& rows) {
  if (rows.empty()) return;
  double lo = static_cast<double>(rows.front().paired_demos), hi = lo;
  for (const StudyRow& r : rows) {
    lo = std::min(lo, static_cast<double>(r.paired_demos));
    hi = std::max(hi, static_cast<double>(r.paired_demos));
  }
  const double l0 = std::log(std::max(1.0, lo)), l1 = std::log(std::max(hi, lo * 1.5));
  const int x0 = f.left + 40, x1 = f.width - f.right - 40;
  auto x = [&](std::size_t demos) {
    return x0 +
           static_cast<int>((x1 - x0) * (std::log(static_cast<double>(demos)) - l0) / (l1 - l0));
  };
  for (const bool contact : {true, false}) {
    std::vector<cv::Point> pts;
    for (const StudyRow& r : rows) {
      const double v = contact ? r.contact_ratio() : r.free_ratio();
      if (std::isfinite(v)) pts.emplace_back(x(r.paired_demos), f.y(v));
    }
    const cv::Scalar colour = contact ? kContact : kFree;
    if (pts.size() > 1) cv::polylines(img, pts, false, colour, 2, cv::LINE_AA);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      cv::circle(img, pts[i], 5, colour, cv::FILLED, cv::LINE_AA);
      if (contact) centred(img, fixed(rows[i].contact_ratio(), 2), pts[i] - cv::Point(0, 16), 0.45);
    }
  }
  for (const StudyRow& r : rows)
    centred(img, std::to_string(r.paired_demos), {x(r.paired_demos), f.bottom + 20}, 0.45);
  centred(img, "paired demos (log scale)", {(x0 + x1) / 2, f.bottom + 44}, 0.5);
}

}  // namespace

void write_study_png(const StudyResult& r, const std::filesystem::path& file) {
  Frame f;
  f.y_max = y_max_of(r.rows);
  cv::Mat img(f.height, f.width, CV_8UC3, kWhite);
  const bool labour = r.options.kind == StudyKind::Labour;
  text(img,
       "Calibration study: " + study_name(r.options.kind) + " (scale " + r.options.scale +
           ", seed " + std::to_string(r.options.seed) + ")",
       {14, 30}, 0.7, kInk, 2);
  text(img,
       labour ? "P+/P- RMSE averaged over the calibration objects, test split"
              : "P+/P- RMSE on each object left out of training, test split",
       {14, 58}, 0.55);
  draw_axes(img, f, labour ? kLabourContactGoal : kLeftOutContactGoal);
  if (labour)
    draw_curve(img, f, r.rows);
  else
    draw_bars(img, f, r.rows);
  legend(img, f);
  save(img, file);
}

}  // namespace seedumi
