// yaw_turn: a HexSat attitude reference turned about the plate's normal (body z), and the
// rest-to-rest yaw profile that turns it. Wear levelling (docs/physics.md section 2,
// "Propellant endurance"; firmware/algorithms/dups_propellant) brings another side of the
// plate aft by 60 deg steps in yaw: the pointing modes keep their reference and fly it
// turned by the profile's angle.
//
// Turning a reference (q, omega, omegadot; attitude_reference.hpp, reference body axes) by a
// yaw psi(t) about its own z axis, with C = Rz(psi) (old body <- new body):
//   q'        = q Rz(psi)
//   omega'    = C^T omega + psidot z
//   omegadot' = C^T omegadot + psidot (C^T omega) x z + psiddot z
// The middle term is the transport term: omega' is resolved in axes that themselves turn at
// psidot about z relative to the old body, so its body-axis derivative picks up
// -psidot z x (C^T omega). yaw_turn_test checks all three against finite differences, and
// fails without that term.
//
// The profile is time-optimal within a rate and an acceleration limit (bang-coast-bang):
// accelerate at a to the rate limit v, coast, decelerate; a turn shorter than v^2/a never
// reaches v (triangle). 60 deg at v = 0.1 deg/s, a = 0.001 deg/s^2 takes 700 s.
// OS-free, no heap, closed forms.
#pragma once

#include "attitude_reference.hpp"

namespace pixelrig::hexsat_attitude {

struct YawState {
  double angle_rad;     //!< [rad] psi, about the reference's body z
  double rate_rad_s;    //!< [rad/s] psidot
  double accel_rad_s2;  //!< [rad/s^2] psiddot
};

//! The reference turned by yaw about its body z (see above).
AttitudeReference yawed(const AttitudeReference& ref, const YawState& yaw);

struct YawTurnLimits {
  double max_rate_rad_s;     //!< [rad/s] v > 0
  double max_accel_rad_s2;   //!< [rad/s^2] a > 0
};

class YawTurn {
 public:
  //! Plans the turn from from_rad by delta_rad (signed), starting at start_s. False (and the
  //! turn left as it was) when a figure is not finite or a limit not positive.
  bool plan(double from_rad, double delta_rad, double start_s, const YawTurnLimits& limits);
  //! The yaw at t_s: from_rad at rest before the start, from + delta at rest after the end.
  YawState at(double t_s) const;
  double start_s() const { return start_s_; }
  double end_s() const { return start_s_ + 2.0 * accel_s_ + coast_s_; }
  double target_rad() const { return from_rad_ + delta_rad_; }

 private:
  double from_rad_ = 0.0, delta_rad_ = 0.0, start_s_ = 0.0;
  double accel_s_ = 0.0;  // [s] each of the two acceleration phases
  double coast_s_ = 0.0;  // [s] at the peak rate
  double rate_ = 0.0;     // [rad/s] peak rate reached, >= 0
  double accel_ = 0.0;    // [rad/s^2] a
  double sign_ = 1.0;
};

}  // namespace pixelrig::hexsat_attitude
