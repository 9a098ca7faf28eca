#pragma once
// The power law of small-strain velocity against stress, V = α (σ/σ_ref)^β
// with σ_ref = 1 kPa (reference paper §5, Table 2), fitted by least squares
// on ln V = ln α + β ln(σ/σ_ref).
//
// Uncertainty: the standard errors of the straight-line fit with the residual
// variance s² = Σ r²/(n-2), se(β) = s/√Sxx, se(ln α) = s √(1/n + x̄²/Sxx)
// (x = ln σ/σ_ref, Sxx = Σ (x - x̄)²); α's standard error is α se(ln α) (first
// order). With two points the line is exact and no error is given (NaN).

#include <cstddef>
#include <span>

namespace cemdem {

struct PowerLawFit {
  double alpha = 0;     // V at σ = σ_ref [m/s]
  double beta = 0;      // exponent [-]
  double alpha_std = 0; // standard error of α [m/s] (NaN with two points)
  double beta_std = 0;  // standard error of β [-] (NaN with two points)
  double r2 = 0;        // coefficient of determination of the log-log line [-]
  std::size_t points = 0;
};

// Throws Error with fewer than two points, a non-positive value, or a single stress.
PowerLawFit fit_power_law(std::span<const double> sigma, std::span<const double> v,
                          double sigma_ref = 1e3);

} // namespace cemdem
