#pragma once
// The numbers of a triaxial shear curve, defined once: summary.json
// (triaxial/triaxial_output.cc), `cemdem compare` (apps/compare_*.cc) and the
// observables of the sim-to-real gap tool (gap/observables.h) all call
// curve_metrics, so that no two of them can disagree.
//
// Strains are zeroed at the start of the first shear stage, compression
// positive (triaxial/triaxial_output.h); stresses in Pa.
//
// Its own small library (cemdem_curve_metrics, dem only): the triaxial output
// below gap/ needs it, and gap/ sits above the triaxial cell.

#include <cstddef>
#include <optional>
#include <vector>

namespace cemdem {

// The history rows of the shear stages, in order.
struct ShearCurve {
  std::vector<double> axial_strain, volumetric_strain, q; // [-], [-], [Pa]
  std::vector<double> sigma_radial;                       // σ3 [Pa]; may be empty
  // Bond counts of each row, cumulative over the run; may be empty (no counts).
  std::vector<double> bonds_intact, bonds_broken_normal, bonds_broken_shear;
  std::size_t size() const { return axial_strain.size(); }
};

struct CurveMetrics {
  double peak_q = 0;         // largest q [Pa]
  double strain_at_peak = 0; // its axial strain (the first row where it occurs) [-]
  // Secant modulus to half the peak: (q_peak / 2) / εa at the first crossing
  // of q_peak / 2 (linear between rows) [Pa]; 0 if q starts at or above it
  // (or the crossing is at εa <= 0).
  double e50 = 0;
  double q_end = 0;                 // q of the last row [Pa]
  double strain_end = 0;            // [-]
  double volumetric_strain_end = 0; // [-]
  double volumetric_strain_max = 0; // the largest (most compressive) εv of the rows [-]
  // Mean of q over the last `residual_fraction` of the strain range
  // [εa_end (1 - f), εa_end]: ∫ q dεa / (f εa_end), trapezoids, q linear
  // between rows [Pa].
  double residual_q = 0;
  // Largest dilation rate -dεv/dεa (positive = dilating): the least-squares
  // slope of εv(εa) over the rows within ± window/2 of each row whose window
  // lies inside the curve; window 0: between consecutive rows. 0 if the
  // specimen never dilates [-].
  double max_dilation_rate = 0;
  double strain_at_max_dilation = 0;                                        // [-]
  double bonds_intact = 0, bonds_broken_normal = 0, bonds_broken_shear = 0; // last row
  // σ_radial of the peak row and of the last row [Pa]; without that column, none.
  std::optional<double> sigma_radial_at_peak, sigma_radial_end;
  // Breakage, from the bond counts (installed = intact + broken of a row):
  // broken / installed at the last row, none without bonds [-];
  std::optional<double> broken_fraction_end;
  // broken in shear / broken in tension at the last row, none while no bond
  // broke in tension [-];
  std::optional<double> shear_over_normal_breakage_end;
  // the first εa at which broken / installed reaches `breakage_onset_fraction`,
  // linear between rows (the first row's εa if it is reached there already:
  // the counts include bonds broken before the shear), none if never [-].
  std::optional<double> strain_at_breakage_onset;
};

struct MetricOptions {
  double residual_fraction = 0.1;         // of the strain range
  double dilation_window = 0.005;         // axial strain [-]
  double breakage_onset_fraction = 0.001; // broken / installed bonds [-]
};

// Throws Error if the curve has fewer than two rows or its axial strain
// decreases.
CurveMetrics curve_metrics(const ShearCurve& c, const MetricOptions& o);

// q of a curve at axial strain `ea` [Pa], linear between rows; the curve's
// strains must be non-decreasing and `ea` inside their range.
double q_at(const ShearCurve& c, double ea);

// How two q–εa curves differ, relative to the larger of the two peaks, from
// the later first row to the earlier peak (pre-peak) and from there to the
// earlier end (post-peak); evaluated at every row of either curve in the
// range, the other curve interpolated.
struct CurveAgreement {
  double start = 0;          // εa where the common range starts [-]
  double pre_peak_end = 0;   // εa where the pre-peak range ends [-]
  double post_peak_end = 0;  // εa where the post-peak range ends [-]
  double reference_q = 0;    // the larger peak [Pa]
  double pre_peak_max = 0;   // max |qA - qB| / reference_q [-]
  double pre_peak_mean = 0;  // ∫ |qA - qB| dεa / (range · reference_q) [-]
  double post_peak_max = 0;  // [-]
  double post_peak_mean = 0; // [-]
  double volumetric_max = 0; // max |εvA - εvB| over the common range [-]
};

CurveAgreement curve_agreement(const ShearCurve& a, const CurveMetrics& ma, const ShearCurve& b,
                               const CurveMetrics& mb);

} // namespace cemdem
