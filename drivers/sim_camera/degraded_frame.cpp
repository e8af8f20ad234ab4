#include "drivers/sim_camera/degraded_frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "drivers/sim_camera/fisheye_layout.hpp"

namespace seedumi {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Silhouette {
  double distance_m;
  std::vector<cv::Point> hull;
  cv::Scalar bgr;
};

// Points on the outside of a geom, in its own frame: enough that the convex
// hull of their projections reads as the geom's outline.
std::vector<cv::Vec3d> outline_points(const mjModel& m, int geom) {
  const mjtNum* size = m.geom_size + 3 * geom;
  std::vector<cv::Vec3d> directions;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x != 0 || y != 0 || z != 0) directions.emplace_back(x, y, z);
  std::vector<cv::Vec3d> points;
  switch (m.geom_type[geom]) {
    case mjGEOM_BOX:
      for (const auto& d : directions)
        points.emplace_back(d[0] * size[0], d[1] * size[1], d[2] * size[2]);
      break;
    case mjGEOM_CAPSULE:
      for (const auto& d : directions) {
        const cv::Vec3d u = d / cv::norm(d);
        for (double cap : {-1.0, 1.0})
          if (u[2] * cap >= 0) points.push_back(size[0] * u + cv::Vec3d(0, 0, cap * size[1]));
      }
      break;
    case mjGEOM_CYLINDER:
      for (int i = 0; i < 12; ++i) {
        const double a = i * kPi / 6;
        for (double cap : {-1.0, 1.0})
          points.emplace_back(size[0] * std::cos(a), size[0] * std::sin(a), cap * size[1]);
      }
      break;
    case mjGEOM_ELLIPSOID:
      for (const auto& d : directions) {
        const cv::Vec3d u = d / cv::norm(d);
        points.emplace_back(u[0] * size[0], u[1] * size[1], u[2] * size[2]);
      }
      break;
    case mjGEOM_MESH: {
      const int mesh = m.geom_dataid[geom];
      if (mesh < 0) break;
      const int first = m.mesh_vertadr[mesh];
      const int count = m.mesh_vertnum[mesh];
      const int stride = std::max(1, count / 200);
      for (int v = 0; v < count; v += stride) {
        const float* p = m.mesh_vert + 3 * (first + v);
        points.emplace_back(p[0], p[1], p[2]);
      }
      break;
    }
    default:  // spheres, and anything else as its bounding sphere
      for (const auto& d : directions) points.push_back(m.geom_rbound[geom] * d / cv::norm(d));
      break;
  }
  return points;
}

cv::Scalar geom_colour(const mjModel& m, int geom) {
  const float* rgba = m.geom_rgba + 4 * geom;
  const int material = m.geom_matid[geom];
  // MuJoCo's rule: a material's colour wins over the geom's default grey.
  if (material >= 0) rgba = m.mat_rgba + 4 * material;
  return {255.0 * rgba[2], 255.0 * rgba[1], 255.0 * rgba[0], 255.0 * rgba[3]};
}

// Breaks `text` into lines of at most `width` characters at spaces.
std::vector<std::string> wrap(const std::string& text, std::size_t width) {
  std::vector<std::string> lines;
  std::string line;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find(' ', start);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(start, end - start);
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
    start = end + 1;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

enum class Backing : std::uint8_t { None = 0, DarkBox };

// Centred text; on a dark box where it must be readable over the schematic.
void text_line(cv::Mat& img, const std::string& text, int y, double scale, int thickness,
               const cv::Scalar& colour, Backing backing) {
  int baseline = 0;
  const auto size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
  const cv::Point origin((img.cols - size.width) / 2, y);
  const int pad = 4;
  if (backing == Backing::DarkBox)
    cv::rectangle(img, {origin.x - pad, origin.y - size.height - pad},
                  {origin.x + size.width + pad, origin.y + baseline + pad}, {25, 25, 25},
                  cv::FILLED);
  cv::putText(img, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv::LINE_AA);
}

}  // namespace

void draw_degraded_frame(const mjModel& m, const mjData& d, const cv::Vec3d& position,
                         const cv::Matx33d& world_from_camera, const CameraIntrinsics& in,
                         const std::string& reason, cv::Mat& bgr) {
  bgr.setTo(cv::Scalar::all(0));
  const double s = in.width / 800.0;
  const cv::Point centre(int(std::lround(in.cx)), int(std::lround(in.cy)));
  const int circle_px = int(image_circle_radius_px(in));
  cv::circle(bgr, centre, circle_px, {48, 44, 40}, cv::FILLED, cv::LINE_AA);

  // Painter's algorithm over convex outlines: far geoms first.
  const cv::Matx33d camera_from_world = world_from_camera.t();
  std::vector<Silhouette> silhouettes;
  std::vector<cv::Point3d> in_camera;
  std::vector<cv::Point2d> pixels;
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.geom_group[g] > 2 || m.geom_type[g] == mjGEOM_PLANE) continue;
    const cv::Scalar colour = geom_colour(m, g);
    if (colour[3] <= 0) continue;
    const mjtNum* x = d.geom_xpos + 3 * g;
    const mjtNum* r = d.geom_xmat + 9 * g;
    const cv::Matx33d world_from_geom(r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8]);
    const cv::Vec3d origin(x[0], x[1], x[2]);
    in_camera.clear();
    std::vector<cv::Vec3d> points_in_camera;
    int in_front = 0;
    for (const auto& p : outline_points(m, g)) {
      points_in_camera.push_back(camera_from_world * (origin + world_from_geom * p - position));
      if (points_in_camera.back()[2] > 0) ++in_front;
    }
    // A geom mostly in front (the table under the hand) keeps its points
    // behind the camera, moved to the horizon in their direction, so it
    // covers its side of the image; one mostly behind keeps only its front.
    const bool to_horizon = 2 * in_front >= int(points_in_camera.size());
    for (cv::Vec3d c : points_in_camera) {
      const double sideways = std::hypot(c[0], c[1]);
      if (c[2] <= 1e-3 * sideways) {
        if (!to_horizon || sideways < 1e-9) continue;
        c[2] = 1e-3 * sideways;
      }
      in_camera.emplace_back(c[0], c[1], c[2]);
    }
    if (in_camera.size() < 3) continue;
    cv::fisheye::projectPoints(in_camera, pixels, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                               camera_matrix(in), distortion_vector(in));
    std::vector<cv::Point> points;
    for (const auto& p : pixels)
      points.emplace_back(int(std::lround(std::clamp(p.x, -4.0 * in.width, 5.0 * in.width))),
                          int(std::lround(std::clamp(p.y, -4.0 * in.height, 5.0 * in.height))));
    Silhouette outline;
    outline.distance_m = cv::norm(camera_from_world * (origin - position));
    cv::convexHull(points, outline.hull);
    outline.bgr = 0.85 * colour;
    silhouettes.push_back(std::move(outline));
  }
  std::sort(silhouettes.begin(), silhouettes.end(),
            [](const Silhouette& a, const Silhouette& b) { return a.distance_m > b.distance_m; });
  cv::Mat layer = bgr.clone();
  for (const auto& sil : silhouettes) {
    cv::fillConvexPoly(layer, sil.hull, sil.bgr, cv::LINE_AA);
    cv::polylines(layer, sil.hull, true, {20, 20, 20}, std::max(1, int(s)), cv::LINE_AA);
  }
  cv::Mat circle_mask(bgr.size(), CV_8UC1, cv::Scalar(0));
  cv::circle(circle_mask, centre, circle_px, cv::Scalar(255), cv::FILLED);
  layer.copyTo(bgr, circle_mask);
  cv::circle(bgr, centre, circle_px, {110, 110, 110}, std::max(1, int(2 * s)), cv::LINE_AA);

  // The banner: red band, white capitals, and a red frame around the image.
  const cv::Scalar red(0, 0, 220);
  const cv::Scalar white(255, 255, 255);
  cv::rectangle(bgr, {0, 0}, {bgr.cols - 1, bgr.rows - 1}, red, std::max(2, int(8 * s)));
  const int band_top = int(330 * s);
  const int band_height = int(120 * s);
  cv::rectangle(bgr, {0, band_top}, {bgr.cols, band_top + band_height}, red, cv::FILLED);
  text_line(bgr, kDegradedBanner, band_top + int(52 * s), 1.05 * s, std::max(1, int(3 * s)), white,
            Backing::None);
  text_line(bgr, "schematic: geom outlines projected with cv::fisheye (KB4)",
            band_top + int(92 * s), 0.55 * s, std::max(1, int(s)), white, Backing::None);
  int y = band_top + band_height + int(28 * s);
  for (const auto& line : wrap(reason, 70)) {
    text_line(bgr, line, y, 0.45 * s, 1, {200, 200, 255}, Backing::DarkBox);
    y += int(20 * s);
  }
  char clock[64];
  std::snprintf(clock, sizeof(clock), "sim time %.3f s", d.time);
  text_line(bgr, clock, int(770 * s), 0.55 * s, 1, white, Backing::DarkBox);
}

}  // namespace seedumi
