#include "vigor/projective/space_homography.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <random>
#include <string>

#include "vigor/projective/degeneracy.hpp"
#include "vigor/projective/least_squares.hpp"
#include "vigor/projective/refusal.hpp"

namespace vigor::projective {
namespace {

// With unit columns, |det| is the volume they span (at most 1; about 0.1 for five whitened
// points well spread in space): below this, four points are one plane within the noise of a
// detector (1e-4 of the image), which leaves the basis, and H, undetermined.
constexpr double kMinBasisVolume = 1e-3;

Eigen::Matrix4d unit_norm(const Eigen::Matrix4d& H) {
  Eigen::Matrix4d out = H / H.norm();
  // One sign too, so that equal homographies compare equal entry by entry.
  Eigen::Index r, c;
  out.cwiseAbs().maxCoeff(&r, &c);
  return out(r, c) < 0 ? Eigen::Matrix4d(-out) : out;
}

// The worst of the four reprojection errors of correspondence i under H.
double worst_error_px(const Eigen::Matrix4d& H, const Eigen::Matrix4d& H_inverse,
                      const ObservedReconstruction& ref, const ObservedReconstruction& cur,
                      std::size_t i) {
  const Eigen::Vector4d forward = H * ref.points[i], backward = H_inverse * cur.points[i];
  const double e[4] = {(project(cur.left, forward) - cur.x_left[i]).norm(),
                       (project(cur.right, forward) - cur.x_right[i]).norm(),
                       (project(ref.left, backward) - ref.x_left[i]).norm(),
                       (project(ref.right, backward) - ref.x_right[i]).norm()};
  double worst = 0;
  for (double v : e) worst = std::isfinite(v) ? std::max(worst, v) : 1e300;
  return worst;
}

// One point's best fit under a given H: its reference-frame position minimising the
// reprojection error in the four images. A correspondence is judged by this, not by transferring
// one pair's triangulation (whose depth error the other pair sees across its baseline).
class PointUnderH : public LocalProblem {
 public:
  PointUnderH(const Eigen::Matrix4d& H, const ObservedReconstruction& ref,
              const ObservedReconstruction& cur, std::size_t i)
      : H_(H), ref_(ref), cur_(cur), i_(i), X_(ref.points[i].normalized()) {
    basis_ = tangent_basis(X_);
  }
  int tangent_dimension() const override { return 3; }
  int residual_count() const override { return 8; }
  Eigen::VectorXd residuals(const Eigen::VectorXd& step) const override {
    const Eigen::Vector4d X = retract(X_, basis_, step), HX = H_ * X;
    Eigen::VectorXd r(8);
    r << project(ref_.left, X) - ref_.x_left[i_], project(ref_.right, X) - ref_.x_right[i_],
        project(cur_.left, HX) - cur_.x_left[i_], project(cur_.right, HX) - cur_.x_right[i_];
    return r;
  }
  void apply(const Eigen::VectorXd& step) override {
    X_ = retract(X_, basis_, step);
    basis_ = tangent_basis(X_);
  }

 private:
  const Eigen::Matrix4d& H_;
  const ObservedReconstruction& ref_;
  const ObservedReconstruction& cur_;
  std::size_t i_;
  Eigen::Vector4d X_;
  Eigen::MatrixXd basis_;
};

// The worst image residual of correspondence i at its best fit under H.
double fitted_error_px(const Eigen::Matrix4d& H, const ObservedReconstruction& ref,
                       const ObservedReconstruction& cur, std::size_t i) {
  PointUnderH problem(H, ref, cur, i);
  SolveOptions options;
  options.max_iterations = 20;
  const SolveSummary s = solve_levenberg_marquardt(problem, options);
  double worst = 0;
  for (int k = 0; k < 4; ++k) worst = std::max(worst, s.residuals.segment<2>(2 * k).norm());
  return std::isfinite(worst) ? worst : 1e300;
}

// Maximum likelihood over H and the reference-frame points: each point reprojects in the two
// reference cameras directly and in the two current cameras through H (Csurka & Horaud §5).
class FourImageBundle : public LocalProblem {
 public:
  FourImageBundle(const ObservedReconstruction& ref, const ObservedReconstruction& cur,
                  std::vector<std::size_t> used, const Eigen::Matrix4d& H)
      : ref_(ref), cur_(cur), used_(std::move(used)), H_(H) {
    for (auto i : used_) X_.push_back(ref.points[i].normalized());
    rebase();
  }
  int tangent_dimension() const override { return 15 + 3 * static_cast<int>(X_.size()); }
  int residual_count() const override { return 8 * static_cast<int>(X_.size()); }
  Eigen::VectorXd residuals(const Eigen::VectorXd& step) const override {
    const Eigen::Matrix4d H = H_at(step);
    Eigen::VectorXd r(residual_count());
    for (std::size_t k = 0; k < X_.size(); ++k) {
      const std::size_t i = used_[k];
      const Eigen::Vector4d X = X_at(k, step), HX = H * X;
      const auto o = 8 * static_cast<Eigen::Index>(k);
      r.segment<2>(o) = project(ref_.left, X) - ref_.x_left[i];
      r.segment<2>(o + 2) = project(ref_.right, X) - ref_.x_right[i];
      r.segment<2>(o + 4) = project(cur_.left, HX) - cur_.x_left[i];
      r.segment<2>(o + 6) = project(cur_.right, HX) - cur_.x_right[i];
    }
    return r;
  }
  void apply(const Eigen::VectorXd& step) override {
    H_ = H_at(step);
    for (std::size_t k = 0; k < X_.size(); ++k) X_[k] = X_at(k, step);
    rebase();
  }
  const Eigen::Matrix4d& H() const { return H_; }
  const Eigen::MatrixXd& H_basis() const { return H_basis_; }
  const std::vector<Eigen::Vector4d>& points() const { return X_; }

 private:
  void rebase() {
    H_basis_ = tangent_basis(Eigen::Map<const Eigen::Matrix<double, 16, 1>>(H_.data()));
    X_bases_.clear();
    for (const auto& X : X_) X_bases_.push_back(tangent_basis(X));
  }
  Eigen::Matrix4d H_at(const Eigen::VectorXd& step) const {
    const Eigen::VectorXd v =
        retract(Eigen::Map<const Eigen::Matrix<double, 16, 1>>(H_.data()), H_basis_, step.head(15));
    return Eigen::Map<const Eigen::Matrix4d>(v.data());
  }
  Eigen::Vector4d X_at(std::size_t k, const Eigen::VectorXd& step) const {
    return retract(X_[k], X_bases_[k], step.segment<3>(15 + 3 * static_cast<Eigen::Index>(k)));
  }

  const ObservedReconstruction& ref_;
  const ObservedReconstruction& cur_;
  std::vector<std::size_t> used_;
  Eigen::Matrix4d H_;
  std::vector<Eigen::Vector4d> X_;
  Eigen::MatrixXd H_basis_;
  std::vector<Eigen::MatrixXd> X_bases_;
};

void refuse_flat(const ObservedReconstruction& r, const char* which, double min_parallax_px) {
  if (line_residual_px(r.x_left) < min_parallax_px ||
      line_residual_px(r.x_right) < min_parallax_px) {
    throw Refusal(std::string("the points are (nearly) collinear in the ") + which + " images");
  }
  const double parallax = plane_parallax_px(r.x_left, r.x_right);
  if (parallax < min_parallax_px) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "the points lie near one plane (%s pair: %.3f px of parallax against the best "
                  "plane, need %.3f): a homography of P^3 is not determined by coplanar points",
                  which, parallax, min_parallax_px);
    throw Refusal(buf);
  }
}

}  // namespace

std::size_t SpaceHomography::inlier_count() const {
  return static_cast<std::size_t>(std::count(inlier.begin(), inlier.end(), true));
}

Eigen::Matrix4d basis_transform(const std::array<Eigen::Vector4d, 5>& points) {
  Eigen::Matrix4d P;
  for (int i = 0; i < 4; ++i) P.col(i) = points[static_cast<std::size_t>(i)].normalized();
  const Eigen::Vector4d p5 = points[4].normalized();
  if (std::abs(P.determinant()) < kMinBasisVolume) {
    throw Refusal("points 1-4 of the basis are (nearly) coplanar: no projective basis");
  }
  const Eigen::Vector4d lambda = P.partialPivLu().solve(p5);
  // lambda_i = 0 when point 5 lies in the plane of the three others than i.
  for (int i = 0; i < 4; ++i) {
    Eigen::Matrix4d Q = P;
    Q.col(i) = p5;
    if (std::abs(Q.determinant()) < kMinBasisVolume) {
      throw Refusal(
          "point 5 and three of points 1-4 of the basis are (nearly) coplanar: no "
          "projective basis");
    }
  }
  return P * lambda.asDiagonal();
}

Eigen::Matrix4d homography_from_five(const std::array<Eigen::Vector4d, 5>& s1,
                                     const std::array<Eigen::Vector4d, 5>& s2) {
  // Each set whitened first (homogeneous.hpp): the coplanarity test of basis_transform then
  // measures the points' spread, not the basis the reconstruction happens to be in.
  const std::vector<Eigen::Vector4d> v1(s1.begin(), s1.end()), v2(s2.begin(), s2.end());
  const Eigen::Matrix4d W1 = whitening(v1), W2 = whitening(v2);
  std::array<Eigen::Vector4d, 5> w1, w2;
  for (std::size_t i = 0; i < 5; ++i) {
    w1[i] = W1 * s1[i].normalized();
    w2[i] = W2 * s2[i].normalized();
  }
  // T_k maps the canonical basis onto S_k, so T2 T1^-1 maps S1 onto S2 (the order in which the
  // paper's formula, not its prose, composes them).
  const Eigen::Matrix4d T1 = basis_transform(w1), T2 = basis_transform(w2);
  return unit_norm(W2.inverse() * T2 * T1.inverse() * W1);
}

Eigen::Matrix4d homography_dlt(const std::vector<Eigen::Vector4d>& s1,
                               const std::vector<Eigen::Vector4d>& s2) {
  const Eigen::Matrix4d W1 = whitening(s1), W2 = whitening(s2);
  Eigen::MatrixXd A(6 * s1.size(), 16);
  Eigen::Index row = 0;
  for (std::size_t i = 0; i < s1.size(); ++i) {
    const Eigen::Vector4d x1 = (W1 * s1[i].normalized()).normalized();
    const Eigen::Vector4d x2 = (W2 * s2[i].normalized()).normalized();
    // x2 parallel to H x1: x2_a (H x1)_b - x2_b (H x1)_a = 0 for each of the six pairs a < b.
    for (int a = 0; a < 4; ++a) {
      for (int b = a + 1; b < 4; ++b) {
        Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(16);
        for (int c = 0; c < 4; ++c) {
          r(b + 4 * c) += x2(a) * x1(c);  // H(b, c), column-major
          r(a + 4 * c) -= x2(b) * x1(c);
        }
        A.row(row++) = r;
      }
    }
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd h = svd.matrixV().col(15);
  const Eigen::Matrix4d Hw = Eigen::Map<const Eigen::Matrix4d>(h.data());
  return unit_norm(W2.inverse() * Hw * W1);
}

SpaceHomography estimate_space_homography(const ObservedReconstruction& reference,
                                          const ObservedReconstruction& current,
                                          const SpaceHomographyOptions& options) {
  const std::size_t n = reference.points.size();
  if (current.points.size() != n || reference.x_left.size() != n || reference.x_right.size() != n ||
      current.x_left.size() != n || current.x_right.size() != n) {
    throw Refusal("the two reconstructions do not hold the same points");
  }
  if (n < options.min_points) {
    throw Refusal("only " + std::to_string(n) + " points seen in all four images (H needs " +
                  std::to_string(options.min_points) + ")");
  }
  // A plane homography fitted to fewer than 7 points leaves too few residuals to measure their
  // parallax; five or six points are judged by the basis test alone (four of them coplanar).
  if (n >= 7) {
    refuse_flat(reference, "reference", options.min_parallax_px);
    refuse_flat(current, "current", options.min_parallax_px);
  }

  std::mt19937_64 rng(options.seed);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::vector<std::size_t> best;
  int iterations = options.max_iterations;
  for (int it = 0; it < iterations; ++it) {
    std::array<Eigen::Vector4d, 5> s1, s2;
    if (n == 5) {
      iterations = 1;  // one sample: the exact solution
    } else {
      std::shuffle(order.begin(), order.end(), rng);
    }
    for (std::size_t k = 0; k < 5; ++k) {
      s1[k] = reference.points[order[k]];
      s2[k] = current.points[order[k]];
    }
    Eigen::Matrix4d H;
    try {
      H = homography_from_five(s1, s2);
    } catch (const Refusal& e) {
      if (n == 5) throw;
      continue;  // a degenerate sample: another one
    }
    const Eigen::Matrix4d H_inverse = H.inverse();
    std::vector<std::size_t> inliers;
    for (std::size_t i = 0; i < n; ++i) {
      // Transferred triangulations carry one pair's depth error into the other: a looser test
      // here, the exact one (each point fitted under H) after the refinement.
      if (worst_error_px(H, H_inverse, reference, current, i) <= 3 * options.inlier_threshold_px) {
        inliers.push_back(i);
      }
    }
    if (inliers.size() > best.size()) {
      best = inliers;
      const double w = static_cast<double>(best.size()) / static_cast<double>(n);
      const double needed =
          std::log(1 - options.confidence) / std::log(1 - std::pow(w, 5) + 1e-300);
      if (std::isfinite(needed)) iterations = std::min(iterations, static_cast<int>(needed) + 1);
    }
  }
  if (best.size() < options.min_points) {
    throw Refusal("only " + std::to_string(best.size()) + " of " + std::to_string(n) +
                  " points agree with one homography within the inlier threshold (need " +
                  std::to_string(options.min_points) +
                  "): the scene moved non-rigidly, or the "
                  "matches are wrong");
  }
  // Local optimisation (a five-point solution on noisy points misjudges the others): the DLT
  // and the bundle on the inliers, then every correspondence the refined H explains, until the
  // set no longer changes.
  std::unique_ptr<FourImageBundle> bundle;
  SolveSummary s;
  for (int round = 0; round < 5; ++round) {
    std::vector<Eigen::Vector4d> s1, s2;
    for (auto i : best) {
      s1.push_back(reference.points[i]);
      s2.push_back(current.points[i]);
    }
    bundle = std::make_unique<FourImageBundle>(reference, current, best, homography_dlt(s1, s2));
    s = solve_levenberg_marquardt(*bundle);
    const Eigen::Matrix4d H = bundle->H();
    std::vector<std::size_t> explained;
    for (std::size_t i = 0; i < n; ++i) {
      if (fitted_error_px(H, reference, current, i) <= options.inlier_threshold_px) {
        explained.push_back(i);
      }
    }
    if (explained == best || explained.size() < options.min_points) break;
    best = explained;
  }
  SpaceHomography out;
  out.H = unit_norm(bundle->H());
  out.inlier.assign(n, false);
  out.reference_points.assign(n, Eigen::Vector4d::Zero());
  for (std::size_t k = 0; k < best.size(); ++k) {
    out.inlier[best[k]] = true;
    out.reference_points[best[k]] = bundle->points()[k];
  }
  out.rms_px = s.final_rms;
  // 8 coordinates per point; 3 per point and 15 for H estimated.
  const double dof = std::max(1.0, 5.0 * static_cast<double>(best.size()) - 15.0);
  const double variance =
      std::max(s.residuals.squaredNorm() / dof, options.floor_sigma_px * options.floor_sigma_px);
  out.sigma_px = std::sqrt(variance);
  const Eigen::MatrixXd JtJ = s.jacobian.transpose() * s.jacobian;
  const Eigen::MatrixXd full = variance * JtJ.completeOrthogonalDecomposition().pseudoInverse();
  const Eigen::MatrixXd& B = bundle->H_basis();
  // (The covariance of -H is that of H: unit_norm's sign needs no care here.)
  out.covariance = B * full.topLeftCorner(15, 15) * B.transpose();
  return out;
}

}  // namespace vigor::projective
