#pragma once
// M-estimator pieces for iteratively reweighted least squares.

#include <vector>

namespace vigor::edge_tracker {

// The Tukey biweight's tuning constant for 95 % efficiency under Gaussian noise.
inline constexpr double kTukeyC = 4.6851;
// sigma = kMadToSigma * MAD for Gaussian noise.
inline constexpr double kMadToSigma = 1.4826;

// w(r) = (1 - (r/c)^2)^2 for |r| < c, else 0.
double tukey_weight(double residual, double c);

// 1.4826 * median(|r_i - median(r)|), at least `floor` (a perfect fit must not make every slightly
// off measurement an outlier). `floor` for an empty input.
double robust_sigma(const std::vector<double>& residuals, double floor);
// The same without copies: `residuals` is reordered and overwritten (scratch afterwards).
double robust_sigma_in_place(std::vector<double>& residuals, double floor);

}  // namespace vigor::edge_tracker
