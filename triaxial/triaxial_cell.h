#pragma once
// The triaxial cell: two rigid platens and a lateral boundary around a
// cylindrical specimen on the z axis, their control laws, and the
// specimen-scale measurements taken from them.
//
// Controls: `hold` (nothing moves), `isotropic` (platens and lateral boundary
// under stress servo to one confining stress), `shear` (platens approach each
// other at a constant speed set from the strain rate and the height at the
// start of shear — a strain-controlled press — while the lateral boundary
// holds the cell pressure).

#include "coupling/lateral_boundary.h"
#include "dem/plane_wall.h"
#include "dem/simulation.h"
#include "triaxial/servo.h"

#include <memory>

namespace cemdem {

struct CellState {
  double height = 0;       // platen gap [m]
  double volume = 0;       // enclosed volume [m^3]
  double sigma_axial = 0;  // mean of the two platen stresses [Pa]
  double sigma_radial = 0; // radial stress from the lateral boundary [Pa]
  double q() const { return sigma_axial - sigma_radial; }
  double p() const { return (sigma_axial + 2.0 * sigma_radial) / 3.0; }
};

class TriaxialCell {
public:
  enum class Control { hold, isotropic, shear };

  // Adds the platens (at z = 0 and z = height) and `lateral` to `sim`.
  TriaxialCell(Simulation& sim, double height, std::unique_ptr<LateralBoundary> lateral,
               std::uint16_t platen_material, const ServoGain& gain);

  void hold();
  void isotropic(double sigma);
  // Axial compression at `strain_rate` [1/s] (of the current height) with
  // cell pressure `sigma3` [Pa].
  void shear(double strain_rate, double sigma3);
  Control control() const { return control_; }

  // Sets the boundary speeds for the coming step; call before Simulation::step.
  void before_step();
  // Lets the lateral boundary follow the platens; call after Simulation::step.
  void after_step();

  CellState state() const;
  // Largest relative deviation of a platen or the lateral boundary from the
  // confining stress [-].
  double stress_error() const;
  double platen_area() const;

  // The control state (law, target stress, platen speed); the platens and the
  // lateral boundary save themselves with the Simulation's boundaries.
  void save(StateArchive& a) const;
  void load(const StateArchive& a);

  PlaneWall& bottom() { return *bottom_; }
  PlaneWall& top() { return *top_; }
  const PlaneWall& bottom() const { return *bottom_; }
  const PlaneWall& top() const { return *top_; }
  LateralBoundary& lateral() { return *lateral_; }
  const LateralBoundary& lateral() const { return *lateral_; }

private:
  double platen_stress(const PlaneWall& w, double sign) const;

  Simulation& sim_;
  PlaneWall* bottom_;
  PlaneWall* top_;
  LateralBoundary* lateral_;
  std::uint16_t platen_material_;
  ServoGain gain_;
  Control control_ = Control::hold;
  double sigma_ = 0;
  double platen_speed_ = 0;
};

} // namespace cemdem
