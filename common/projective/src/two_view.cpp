#include "vigor/projective/two_view.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <optional>
#include <string>

#include "vigor/projective/degeneracy.hpp"
#include "vigor/projective/least_squares.hpp"
#include "vigor/projective/refusal.hpp"

namespace vigor::projective {
namespace {

std::string px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f px", v);
  return buf;
}

std::vector<cv::Point2d> to_cv(const std::vector<Eigen::Vector2d>& points) {
  std::vector<cv::Point2d> out;
  out.reserve(points.size());
  for (const auto& p : points) out.emplace_back(p.x(), p.y());
  return out;
}

// The larger of the two distances of a match from its epipolar lines.
double epipolar_distance_px(const Eigen::Matrix3d& F, const Eigen::Vector2d& xl,
                            const Eigen::Vector2d& xr) {
  const Eigen::Vector3d l_right = F * xl.homogeneous(), l_left = F.transpose() * xr.homogeneous();
  const double algebraic = std::abs(xr.homogeneous().dot(l_right));
  return std::max(algebraic / l_right.head<2>().norm(), algebraic / l_left.head<2>().norm());
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// The Gold Standard bundle: the right camera (12 entries up to scale) and the points, the left
// camera fixed at N_l^-1 [I | 0]; residuals in pixels in both images.
class TwoViewBundle : public LocalProblem {
 public:
  TwoViewBundle(Matrix34 left, Matrix34 right_normalised, Eigen::Matrix3d right_denormalise,
                std::vector<Eigen::Vector4d> points, std::vector<Eigen::Vector2d> x_left,
                std::vector<Eigen::Vector2d> x_right)
      : left_(std::move(left)),
        right_(std::move(right_normalised)),
        denormalise_(std::move(right_denormalise)),
        points_(std::move(points)),
        x_left_(std::move(x_left)),
        x_right_(std::move(x_right)) {
    rebase();
  }
  int tangent_dimension() const override { return 11 + 3 * static_cast<int>(points_.size()); }
  int residual_count() const override { return 4 * static_cast<int>(points_.size()); }

  Eigen::VectorXd residuals(const Eigen::VectorXd& step) const override {
    const Matrix34 right = denormalise_ * camera_at(step);
    Eigen::VectorXd r(residual_count());
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const Eigen::Vector4d X = point_at(i, step);
      r.segment<2>(4 * static_cast<Eigen::Index>(i)) = project(left_, X) - x_left_[i];
      r.segment<2>(4 * static_cast<Eigen::Index>(i) + 2) = project(right, X) - x_right_[i];
    }
    return r;
  }
  void apply(const Eigen::VectorXd& step) override {
    right_ = camera_at(step);
    for (std::size_t i = 0; i < points_.size(); ++i) points_[i] = point_at(i, step);
    rebase();
  }
  const Matrix34& right_normalised() const { return right_; }
  const std::vector<Eigen::Vector4d>& points() const { return points_; }

 private:
  void rebase() {
    Eigen::Map<const Eigen::Matrix<double, 12, 1>> v(right_.data());
    camera_basis_ = tangent_basis(v);
    point_bases_.clear();
    for (const auto& X : points_) point_bases_.push_back(tangent_basis(X));
  }
  Matrix34 camera_at(const Eigen::VectorXd& step) const {
    Eigen::Map<const Eigen::Matrix<double, 12, 1>> v(right_.data());
    const Eigen::VectorXd moved = retract(v, camera_basis_, step.head(11));
    return Eigen::Map<const Matrix34>(moved.data());
  }
  Eigen::Vector4d point_at(std::size_t i, const Eigen::VectorXd& step) const {
    return retract(points_[i], point_bases_[i],
                   step.segment<3>(11 + 3 * static_cast<Eigen::Index>(i)));
  }

  Matrix34 left_, right_;
  Eigen::Matrix3d denormalise_;
  std::vector<Eigen::Vector4d> points_;
  std::vector<Eigen::Vector2d> x_left_, x_right_;
  Eigen::MatrixXd camera_basis_;
  std::vector<Eigen::MatrixXd> point_bases_;
};

class PointProblem : public LocalProblem {
 public:
  PointProblem(const Matrix34& left, const Matrix34& right, Eigen::Vector2d x_left,
               Eigen::Vector2d x_right, Eigen::Vector4d X)
      : left_(left), right_(right), x_left_(x_left), x_right_(x_right), X_(X.normalized()) {
    basis_ = tangent_basis(X_);
  }
  int tangent_dimension() const override { return 3; }
  int residual_count() const override { return 4; }
  Eigen::VectorXd residuals(const Eigen::VectorXd& step) const override {
    const Eigen::Vector4d X = retract(X_, basis_, step);
    Eigen::VectorXd r(4);
    r << project(left_, X) - x_left_, project(right_, X) - x_right_;
    return r;
  }
  void apply(const Eigen::VectorXd& step) override {
    X_ = retract(X_, basis_, step);
    basis_ = tangent_basis(X_);
  }
  const Eigen::Vector4d& point() const { return X_; }
  const Eigen::MatrixXd& basis() const { return basis_; }

 private:
  const Matrix34& left_;
  const Matrix34& right_;
  Eigen::Vector2d x_left_, x_right_;
  Eigen::Vector4d X_;
  Eigen::MatrixXd basis_;
};

}  // namespace

std::size_t TwoViewReconstruction::inlier_count() const {
  return static_cast<std::size_t>(std::count(inlier.begin(), inlier.end(), true));
}

std::pair<Matrix34, Matrix34> canonical_cameras(const Eigen::Matrix3d& F) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(F.transpose(), Eigen::ComputeFullV);
  const Eigen::Vector3d e_right = svd.matrixV().col(2);  // F^T e' = 0
  Matrix34 left = Matrix34::Zero();
  left.leftCols<3>().setIdentity();
  Matrix34 right;
  right.leftCols<3>() = skew(e_right) * F;
  right.col(3) = e_right;
  return {left, right};
}

Eigen::Vector4d triangulate_linear(const std::vector<Matrix34>& cameras,
                                   const std::vector<Eigen::Vector2d>& pixels) {
  Eigen::MatrixXd A(2 * cameras.size(), 4);
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    const Matrix34& P = cameras[k];
    // Each row scaled to unit norm: the equations of a far camera weigh as much as a near one's.
    Eigen::RowVector4d a = pixels[k].x() * P.row(2) - P.row(0);
    Eigen::RowVector4d b = pixels[k].y() * P.row(2) - P.row(1);
    A.row(static_cast<Eigen::Index>(2 * k)) = a / std::max(a.norm(), 1e-300);
    A.row(static_cast<Eigen::Index>(2 * k + 1)) = b / std::max(b.norm(), 1e-300);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  return svd.matrixV().col(3).normalized();
}

TriangulatedPoint triangulate_optimal(const Matrix34& left, const Matrix34& right,
                                      const Eigen::Vector2d& x_left, const Eigen::Vector2d& x_right,
                                      double sigma_px) {
  PointProblem problem(left, right, x_left, x_right,
                       triangulate_linear({left, right}, {x_left, x_right}));
  const SolveSummary s = solve_levenberg_marquardt(problem);
  TriangulatedPoint out;
  out.point = problem.point();
  out.rms_px = s.final_rms;
  const Eigen::Matrix3d JtJ = s.jacobian.transpose() * s.jacobian;
  const Eigen::Matrix3d local =
      sigma_px * sigma_px * JtJ.completeOrthogonalDecomposition().pseudoInverse();
  out.covariance = problem.basis() * local * problem.basis().transpose();
  return out;
}

namespace {

Eigen::Matrix3d to_eigen(const cv::Mat& F_cv) {
  Eigen::Matrix3d F;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) F(r, c) = F_cv.at<double>(r, c);
  return F;
}

struct Refined {
  TwoViewReconstruction result;
  std::vector<std::size_t> used;
};

// The Gold Standard on the matches `used`, starting from F.
TwoViewReconstruction refine(const std::vector<Eigen::Vector2d>& left,
                             const std::vector<Eigen::Vector2d>& right,
                             const std::vector<std::size_t>& used, const Eigen::Matrix3d& F,
                             const TwoViewOptions& options) {
  std::vector<Eigen::Vector2d> l, r;
  for (auto i : used) {
    l.push_back(left[i]);
    r.push_back(right[i]);
  }
  const Eigen::Matrix3d Nl = hartley_normalisation(l), Nr = hartley_normalisation(r);
  const auto [P1n, P2n] = canonical_cameras(Nr.inverse().transpose() * F * Nl.inverse());
  const Matrix34 left_px = Nl.inverse() * P1n;
  std::vector<Eigen::Vector4d> X;
  for (std::size_t k = 0; k < l.size(); ++k) {
    X.push_back(triangulate_linear({left_px, Nr.inverse() * P2n}, {l[k], r[k]}));
  }
  TwoViewBundle bundle(left_px, P2n, Nr.inverse(), X, l, r);
  const SolveSummary s = solve_levenberg_marquardt(bundle);
  const Matrix34& P2 = bundle.right_normalised();
  TwoViewReconstruction out;
  out.fundamental = (Nr.transpose() * skew(P2.col(3)) * P2.leftCols<3>() * Nl).normalized();
  out.left = left_px;
  out.right = Nr.inverse() * P2;
  out.rms_px = s.final_rms;
  // 4 coordinates per point; 3 per point and 7 for F are estimated.
  const double dof = std::max(1.0, static_cast<double>(l.size()) - 7.0);
  out.sigma_px = std::max(std::sqrt(s.residuals.squaredNorm() / dof), options.floor_sigma_px);
  out.points.assign(left.size(), Eigen::Vector4d::Zero());
  out.inlier.assign(left.size(), false);
  for (std::size_t k = 0; k < used.size(); ++k) {
    out.points[used[k]] = bundle.points()[k];
    out.inlier[used[k]] = true;
  }
  out.plane_rms_px = plane_parallax_px(l, r);
  return out;
}

std::vector<std::size_t> explained_by(const Eigen::Matrix3d& F,
                                      const std::vector<Eigen::Vector2d>& left,
                                      const std::vector<Eigen::Vector2d>& right, double threshold) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < left.size(); ++i) {
    if (epipolar_distance_px(F, left[i], right[i]) <= threshold) out.push_back(i);
  }
  return out;
}

// Local optimisation (a minimal 7-point model fitted to noisy points misjudges the others):
// refine on the inliers, then take every match the refined geometry explains, until the set no
// longer changes. Empty when fewer than min_matches remain.
std::optional<Refined> locally_optimised(const std::vector<Eigen::Vector2d>& left,
                                         const std::vector<Eigen::Vector2d>& right,
                                         Eigen::Matrix3d F, const TwoViewOptions& options) {
  std::vector<std::size_t> used = explained_by(F, left, right, options.ransac_threshold_px);
  std::optional<Refined> best;
  for (int round = 0; round < 5 && used.size() >= options.min_matches; ++round) {
    TwoViewReconstruction r = refine(left, right, used, F, options);
    F = r.fundamental;
    best = Refined{std::move(r), used};
    std::vector<std::size_t> explained = explained_by(F, left, right, options.ransac_threshold_px);
    if (explained == used) break;
    used = std::move(explained);
  }
  return best;
}

}  // namespace

TwoViewReconstruction reconstruct_two_view(const std::vector<Eigen::Vector2d>& left,
                                           const std::vector<Eigen::Vector2d>& right,
                                           const TwoViewOptions& options) {
  if (left.size() != right.size()) throw Refusal("the two images have different point counts");
  const std::size_t n = left.size();
  if (n < options.min_matches) {
    throw Refusal("only " + std::to_string(n) +
                  " points matched in both images (F needs at least " +
                  std::to_string(options.min_matches) + ")");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!left[i].allFinite() || !right[i].allFinite()) {
      throw Refusal("match " + std::to_string(i) + " is not finite");
    }
  }
  if (line_residual_px(left) < options.min_parallax_px ||
      line_residual_px(right) < options.min_parallax_px) {
    throw Refusal("the points are (nearly) collinear in the images");
  }
  // Two starts: RANSAC's model and the normalised 8-point solution on every match (which
  // is the better one when there is no outlier, and RANSAC's 7-point samples are noisy).
  std::vector<Eigen::Matrix3d> starts;
  std::vector<uchar> mask;
  const cv::Mat ransac =
      cv::findFundamentalMat(to_cv(left), to_cv(right), cv::FM_RANSAC, options.ransac_threshold_px,
                             options.confidence, options.max_iterations, mask);
  if (ransac.rows == 3 && ransac.cols == 3) starts.push_back(to_eigen(ransac));
  const cv::Mat all = cv::findFundamentalMat(to_cv(left), to_cv(right), cv::FM_8POINT);
  if (all.rows == 3 && all.cols == 3) starts.push_back(to_eigen(all));
  std::optional<Refined> best;
  for (const auto& F : starts) {
    auto r = locally_optimised(left, right, F, options);
    if (r && (!best || r->used.size() > best->used.size() ||
              (r->used.size() == best->used.size() && r->result.rms_px < best->result.rms_px))) {
      best = std::move(r);
    }
  }
  if (!best) {
    throw Refusal("fewer than " + std::to_string(options.min_matches) + " of " + std::to_string(n) +
                  " matches agree with one epipolar geometry within " +
                  px(options.ransac_threshold_px));
  }
  if (best->result.plane_rms_px < options.min_parallax_px) {
    throw Refusal("the matches fit one plane homography within " + px(best->result.plane_rms_px) +
                  " (need " + px(options.min_parallax_px) +
                  " of parallax): points near one plane leave F undetermined");
  }
  return std::move(best->result);
}

}  // namespace vigor::projective
