#pragma once
/// @file
/// What a fitted curve sampled on a grid does that the true curve does not, beyond its
/// pointwise error: the extrema it invents and the jumps it makes (any 1D fit judged
/// against a known function; the weight and radius studies of paper Sec. 5 use them).

#include <Eigen/Core>

namespace pdmls {

/// Local extrema of a sampled curve y_0..y_{n-1}: sign changes between successive
/// differences y_{k+1} - y_k, skipping differences with |y_{k+1} - y_k| <= flat (so a plateau
/// between a rise and a fall counts once, and rounding noise on a flat stretch not at all).
/// The end samples are never extrema. Throws Error(input) if flat < 0 or is not finite.
[[nodiscard]] int local_extrema(const Eigen::VectorXd& y, double flat = 0.0);

/// The paper's "fluctuations", counted: local_extrema(fit) - local_extrema(truth), each with
/// flat = 1e-12 max(|fit|, |truth|) (differences at rounding level are flat). Negative when the
/// fit smooths extrema away. Throws Error(input) if the sizes differ.
[[nodiscard]] int spurious_extrema(const Eigen::VectorXd& fit, const Eigen::VectorXd& truth);

/// Largest jump of the fit between neighbouring samples beyond what the true curve does there
/// and beyond the local trend of the error e = fit - truth:
///   max over k = 1..n-3 of |D_k - (D_{k-1} + D_{k+1}) / 2|,  D_k = e_{k+1} - e_k.
/// A discontinuity J of the fit between samples k and k+1 gives |J| + O(h^2 |e''|); a smooth
/// error gives O(h^3 |e'''|) and a kink (jump s in e') at most h |s| / 2, so on a fine grid
/// only true discontinuities stay finite. (The plain max |D_k| would be dominated by h |e'|
/// wherever the data are steep.) 0 for fewer than 4 samples. Throws Error(input) if the
/// sizes differ.
[[nodiscard]] double max_jump(const Eigen::VectorXd& fit, const Eigen::VectorXd& truth);

}  // namespace pdmls
