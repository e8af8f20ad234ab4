#include "core/mapping/polynomial_baseline.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/errors.hpp"

namespace seedumi {
namespace {

constexpr const char* kFormat = "seedumi.polynomial_baseline";

void chebyshev(double x, std::size_t n, double* out) {
  out[0] = 1.0;
  if (n > 1) out[1] = x;
  for (std::size_t k = 2; k < n; ++k) out[k] = 2.0 * x * out[k - 1] - out[k - 2];
}

// Solves the (n x n) symmetric system by Gaussian elimination with partial
// pivoting; false when it is singular.
bool solve(std::vector<double>& a, std::vector<double>& b, std::size_t n) {
  for (std::size_t col = 0; col < n; ++col) {
    std::size_t pivot = col;
    for (std::size_t r = col + 1; r < n; ++r) {
      if (std::abs(a[r * n + col]) > std::abs(a[pivot * n + col])) pivot = r;
    }
    if (std::abs(a[pivot * n + col]) < 1e-12 * std::max(1.0, std::abs(a[0]))) return false;
    if (pivot != col) {
      for (std::size_t c = 0; c < n; ++c) std::swap(a[col * n + c], a[pivot * n + c]);
      std::swap(b[col], b[pivot]);
    }
    for (std::size_t r = col + 1; r < n; ++r) {
      const double f = a[r * n + col] / a[col * n + col];
      for (std::size_t c = col; c < n; ++c) a[r * n + c] -= f * a[col * n + c];
      b[r] -= f * b[col];
    }
  }
  for (std::size_t i = n; i-- > 0;) {
    double s = b[i];
    for (std::size_t c = i + 1; c < n; ++c) s -= a[i * n + c] * b[c];
    b[i] = s / a[i * n + i];
  }
  return true;
}

}  // namespace

double JointPolynomial::evaluate(double encoder_rad) const {
  const double x = std::clamp((encoder_rad - center_rad) / half_range_rad, -1.0, 1.0);
  // Clenshaw recurrence for sum c_k T_k(x).
  double b1 = 0.0;
  double b2 = 0.0;
  for (std::size_t k = coefficients.size(); k-- > 1;) {
    const double b0 = 2.0 * x * b1 - b2 + coefficients[k];
    b2 = b1;
    b1 = b0;
  }
  return x * b1 - b2 + (coefficients.empty() ? 0.0 : coefficients[0]);
}

PolynomialBaseline PolynomialBaseline::fit(std::span<const JointVector> encoder_rad,
                                           std::span<const JointVector> target_rad,
                                           const PolynomialFitOptions& options) {
  if (options.degree < 1 || options.degree > kMaxPolynomialDegree) {
    throw ConfigError("polynomial baseline: degree must be in 1.." +
                      std::to_string(kMaxPolynomialDegree) + ", got " +
                      std::to_string(options.degree));
  }
  if (encoder_rad.size() != target_rad.size()) {
    throw ConfigError("polynomial baseline: " + std::to_string(encoder_rad.size()) +
                      " encoder samples but " + std::to_string(target_rad.size()) + " targets");
  }
  PolynomialBaseline model;
  model.degree_ = options.degree;
  const auto n = static_cast<std::size_t>(options.degree) + 1;
  std::vector<double> basis(n);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const std::string name(HandLayout::wuji().joint(j).name);
    double lo = INFINITY;
    double hi = -INFINITY;
    std::size_t used = 0;
    for (std::size_t i = 0; i < encoder_rad.size(); ++i) {
      if (!std::isfinite(encoder_rad[i][j]) || !std::isfinite(target_rad[i][j])) continue;
      lo = std::min(lo, encoder_rad[i][j]);
      hi = std::max(hi, encoder_rad[i][j]);
      ++used;
    }
    if (used < n || !(hi - lo > 1e-6)) {
      throw ConfigError("polynomial baseline: joint " + name +
                        " has too few distinct encoder values (" + std::to_string(used) +
                        " samples, range " + std::to_string(used ? hi - lo : 0.0) +
                        " rad) for degree " + std::to_string(options.degree));
    }
    JointPolynomial& p = model.joints_[j];
    p.center_rad = 0.5 * (lo + hi);
    p.half_range_rad = 0.5 * (hi - lo);
    std::vector<double> ata(n * n, 0.0);
    std::vector<double> atb(n, 0.0);
    for (std::size_t i = 0; i < encoder_rad.size(); ++i) {
      if (!std::isfinite(encoder_rad[i][j]) || !std::isfinite(target_rad[i][j])) continue;
      chebyshev((encoder_rad[i][j] - p.center_rad) / p.half_range_rad, n, basis.data());
      for (std::size_t r = 0; r < n; ++r) {
        atb[r] += basis[r] * target_rad[i][j];
        for (std::size_t c = 0; c < n; ++c) ata[r * n + c] += basis[r] * basis[c];
      }
    }
    if (!solve(ata, atb, n)) {
      throw ConfigError("polynomial baseline: joint " + name +
                        ": the least-squares system is singular for degree " +
                        std::to_string(options.degree) + " (too few distinct encoder values)");
    }
    p.coefficients = atb;
    double sq = 0.0;
    for (std::size_t i = 0; i < encoder_rad.size(); ++i) {
      if (!std::isfinite(encoder_rad[i][j]) || !std::isfinite(target_rad[i][j])) continue;
      const double r = p.evaluate(encoder_rad[i][j]) - target_rad[i][j];
      sq += r * r;
    }
    p.fit_rmse_rad = std::sqrt(sq / static_cast<double>(used));
  }
  return model;
}

JointVector PolynomialBaseline::predict(const JointVector& encoder_rad) const {
  JointVector q{};
  for (std::size_t j = 0; j < kJointCount; ++j) q[j] = joints_[j].evaluate(encoder_rad[j]);
  return q;
}

nlohmann::json PolynomialBaseline::to_json() const {
  nlohmann::json joints = nlohmann::json::array();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const JointPolynomial& p = joints_[j];
    joints.push_back({{"name", std::string(HandLayout::wuji().joint(j).name)},
                      {"center_rad", p.center_rad},
                      {"half_range_rad", p.half_range_rad},
                      {"coefficients", p.coefficients},
                      {"fit_rmse_rad", p.fit_rmse_rad}});
  }
  return {{"format", kFormat},
          {"version", 1},
          {"basis", "chebyshev"},
          {"degree", degree_},
          {"joints", joints}};
}

PolynomialBaseline PolynomialBaseline::from_json(const nlohmann::json& j,
                                                 const std::string& source) {
  auto fail = [&](const std::string& field, const std::string& what) -> void {
    throw FormatError(source + ": " + field + ": " + what);
  };
  if (!j.is_object() || j.value("format", "") != kFormat)
    fail("format", std::string("expected \"") + kFormat + "\"");
  if (j.value("version", 0) != 1) fail("version", "expected 1");
  if (j.value("basis", "") != "chebyshev") fail("basis", "expected \"chebyshev\"");
  if (!j.contains("degree") || !j["degree"].is_number_integer() || j["degree"].get<int>() < 1 ||
      j["degree"].get<int>() > kMaxPolynomialDegree) {
    fail("degree", "expected an integer in 1.." + std::to_string(kMaxPolynomialDegree));
  }
  PolynomialBaseline model;
  model.degree_ = j["degree"].get<int>();
  if (!j.contains("joints") || !j["joints"].is_array() || j["joints"].size() != kJointCount) {
    fail("joints", "expected an array of " + std::to_string(kJointCount) + " joints");
  }
  for (std::size_t i = 0; i < kJointCount; ++i) {
    const nlohmann::json& e = j["joints"][i];
    const std::string field = "joints[" + std::to_string(i) + "]";
    const std::string expected(HandLayout::wuji().joint(i).name);
    if (!e.is_object() || e.value("name", "") != expected)
      fail(field + ".name", "expected \"" + expected + "\"");
    JointPolynomial& p = model.joints_[i];
    for (const char* key : {"center_rad", "half_range_rad", "fit_rmse_rad"}) {
      if (!e.contains(key) || !e[key].is_number() || !std::isfinite(e[key].get<double>())) {
        fail(field + "." + key, "expected a finite number");
      }
    }
    p.center_rad = e["center_rad"].get<double>();
    p.half_range_rad = e["half_range_rad"].get<double>();
    p.fit_rmse_rad = e["fit_rmse_rad"].get<double>();
    if (!(p.half_range_rad > 0.0)) fail(field + ".half_range_rad", "expected a positive number");
    const nlohmann::json& c = e.value("coefficients", nlohmann::json());
    if (!c.is_array() || c.size() != static_cast<std::size_t>(model.degree_) + 1) {
      fail(field + ".coefficients", "expected " + std::to_string(model.degree_ + 1) + " numbers");
    }
    for (const auto& v : c) {
      if (!v.is_number() || !std::isfinite(v.get<double>()))
        fail(field + ".coefficients", "non-finite entry");
      p.coefficients.push_back(v.get<double>());
    }
  }
  return model;
}

void PolynomialBaseline::save(const std::filesystem::path& file) const {
  std::ofstream out(file);
  if (!out) throw IoError(file.string() + ": cannot write the polynomial baseline");
  out << to_json().dump(2) << '\n';
  if (!out) throw IoError(file.string() + ": write failed");
}

PolynomialBaseline PolynomialBaseline::load(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw IoError(file.string() + ": cannot open the polynomial baseline");
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw FormatError(file.string() + ": not valid JSON: " + e.what());
  }
  return from_json(j, file.string());
}

}  // namespace seedumi
