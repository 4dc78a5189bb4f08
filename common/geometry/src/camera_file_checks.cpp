#include <algorithm>
#include <cmath>
#include <string>

#include "camera_file.hpp"

namespace vigor::geometry::detail {

namespace {

std::string number(double v) {
  if (std::isnan(v)) return "nan";  // to_string's "-nan" depends on the sign bit
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string s = std::to_string(v);  // fixed, 6 decimals: trim the zeros for the message
  if (s.find('.') != std::string::npos) {
    s.erase(s.find_last_not_of('0') + 1);
    if (s.back() == '.') s.pop_back();
  }
  return s;
}

}  // namespace

std::optional<DistortionModel> distortion_model_named(const std::string& name) {
  if (name == "plumb_bob") return DistortionModel::kPlumbBob;
  if (name == "rational_polynomial") return DistortionModel::kRationalPolynomial;
  if (name == "equidistant" || name == "fisheye") return DistortionModel::kEquidistant;
  if (name == "none" || name.empty()) return DistortionModel::kNone;
  return std::nullopt;
}

std::string non_finite_problem(const std::vector<double>& v) {
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      return "expected finite numbers, entry " + std::to_string(i) + " is " + number(v[i]);
    }
  }
  return "";
}

std::string camera_matrix_problem(const std::vector<double>& K, int width, int height) {
  if (K.size() != 9) return "expected 9 numbers, got " + std::to_string(K.size());
  if (std::string p = non_finite_problem(K); !p.empty()) return p;
  if (!(K[0] > 0.0 && K[4] > 0.0)) return "expected positive fx (entry 0) and fy (entry 4)";
  if (K[3] != 0.0 || K[6] != 0.0 || K[7] != 0.0 || K[8] != 1.0) {
    return "expected an upper-triangular K with last row (0 0 1)";
  }
  const double cx = K[2], cy = K[5];
  if (cx < -0.5 * width || cx > 1.5 * width || cy < -0.5 * height || cy > 1.5 * height) {
    return "principal point (" + number(cx) + ", " + number(cy) + ") is far outside the " +
           std::to_string(width) + "x" + std::to_string(height) + " image";
  }
  return "";
}

std::string distortion_problem(DistortionModel model, const std::vector<double>& d) {
  if (std::string p = non_finite_problem(d); !p.empty()) return p;
  const size_t n = static_cast<size_t>(coefficient_count(model));
  const bool ok = model == DistortionModel::kNone
                      ? std::all_of(d.begin(), d.end(), [](double v) { return v == 0.0; })
                      : d.size() == n || (model == DistortionModel::kPlumbBob && d.size() == 4);
  if (ok) return "";
  return "expected " + std::to_string(n) + " coefficients for " + to_string(model) + ", got " +
         std::to_string(d.size());
}

}  // namespace vigor::geometry::detail
