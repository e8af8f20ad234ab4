#pragma once
// The DexUMI-style baseline mapping: per joint, a polynomial q_j = p_j(e_j)
// fitted by least squares on free-space (babbling) pairs. The input is
// normalised to x = (e - center) / half_range over the training range and the
// polynomial is written in the Chebyshev basis (well conditioned up to high
// degree); outside the training range x is clamped to [-1, 1], so the mapping
// holds the edge value instead of extrapolating a polynomial.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "core/hand/hand_layout.hpp"

namespace seedumi {

// Callers that fit later (after babbling) check a degree against this up front.
inline constexpr int kMaxPolynomialDegree = 12;

struct PolynomialFitOptions {
  int degree = 3;  // 1..kMaxPolynomialDegree
};

struct JointPolynomial {
  double center_rad = 0.0;
  double half_range_rad = 1.0;
  std::vector<double> coefficients;  // Chebyshev T_0 .. T_degree
  double fit_rmse_rad = 0.0;         // on the training pairs
  double evaluate(double encoder_rad) const;
};

class PolynomialBaseline {
 public:
  // Pairs with a non-finite value in a joint are skipped for that joint.
  // ConfigError if the degree is out of range, the spans differ in length or a
  // joint has too few distinct encoder values for the degree.
  static PolynomialBaseline fit(std::span<const JointVector> encoder_rad,
                                std::span<const JointVector> target_rad,
                                const PolynomialFitOptions& options = {});

  JointVector predict(const JointVector& encoder_rad) const;
  int degree() const { return degree_; }
  const JointPolynomial& joint(std::size_t index) const { return joints_.at(index); }

  nlohmann::json to_json() const;
  // FormatError naming `source` and the bad field.
  static PolynomialBaseline from_json(const nlohmann::json& j, const std::string& source);
  void save(const std::filesystem::path& file) const;                 // IoError
  static PolynomialBaseline load(const std::filesystem::path& file);  // IoError, FormatError

 private:
  int degree_ = 0;
  std::array<JointPolynomial, kJointCount> joints_{};
};

}  // namespace seedumi
