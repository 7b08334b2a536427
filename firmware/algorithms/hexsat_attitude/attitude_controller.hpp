// attitude_controller: the HexSat's attitude control law. It turns a reference
// (attitude_reference.hpp: q_ib_ref, omega_ref, omegadot_ref in reference body axes) and
// the measured attitude (q_ib from attitude determination, omega_b from the gyro) into the
// body torque the pixel scheduler is asked for.
//
// Convention: frames/quaternion.hpp (Hamilton, q_ib body-to-inertial). The attitude error
// is the body relative to the reference, q_rb = q_ib_ref^* q_ib on the shortest path
// (w >= 0), and its rotation vector phi (|phi| <= pi) is the error angle times its axis.
//
// Law (tracking feed-forward plus PD on the quaternion error; Wie, "Space Vehicle Dynamics
// and Control", 7.3, with the reference quantities carried into body axes by q_rb):
//   omega_r  = q_rb^* omega_ref,  omegadot_r = q_rb^* omegadot_ref      (reference, in body)
//   omega_e  = omega_b - omega_r
//   tau = I (omegadot_r - omega_e x omega_r) + omega_b x I omega_b  -  K_p phi  -  K_d omega_e
// The first two terms are the feed-forward (I omegadot_ref + omega x I omega when on the
// reference; the omega_e x omega_r term is the reference's acceleration seen from the
// rotating body); K_p = I omega_n^2, K_d = 2 zeta omega_n I per axis, so each axis responds
// as a second-order system of natural frequency omega_n and damping ratio zeta.
// I from Eq. 2 (rigid_body.hpp).
//
// Deadband: the PD acts on the attitude error beyond attitude_deadband_rad, phi (1 -
// db / |phi|) when |phi| > db and nothing inside it, so the estimate's noise (the sun sensors'
// 0.5 deg through the attitude filter: ~0.15 deg) is not fired at; the torque is continuous
// across the edge. The pointing need (5 deg) is far wider. The feed-forward is always on.
//
// Saturation: the torque is limited to what the DuPS can make at peak power with its
// corner pixels: |tau_z| <= Eq. 16, |(tau_x, tau_y)| <= Eq. 17 (dups_capability.hpp). When
// either binds the whole vector is scaled down (its direction kept) and `saturated` says
// so; the unsaturated demand is reported beside it. The scheduler may deliver less still
// (power, simultaneity: its own status).
//
// OS-free, no heap; update() is const and has no state (no integrator, no wind-up).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "attitude_reference.hpp"
#include "pixel_layout.hpp"

namespace pixelrig::hexsat_attitude {

struct ControllerConfig {
  double natural_frequency_rad_s;  //!< [rad/s] omega_n of the PD loop
  double damping_ratio;            //!< [-] zeta
  double attitude_deadband_rad = 0.0;  //!< [rad] error the PD leaves alone, >= 0
};

struct ControllerInput {
  AttitudeReference reference;
  Eigen::Quaterniond q_ib;        //!< measured attitude (body to inertial)
  Eigen::Vector3d omega_b_rad_s;  //!< measured body rate (gyro), body axes
};

struct ControllerOutput {
  Eigen::Vector3d torque_b_nm;              //!< [N m] demand for the scheduler (saturated)
  Eigen::Vector3d torque_unsaturated_b_nm;  //!< [N m] before the Eqs. 16-17 limits
  bool saturated;                           //!< a limit scaled the torque down
  double attitude_error_rad;                //!< [rad] |phi|, shortest path
  Eigen::Vector3d attitude_error_b_rad;     //!< [rad] phi, body axes
  Eigen::Vector3d rate_error_b_rad_s;       //!< [rad/s] omega_e
};

enum class ControllerStatus : std::uint8_t { kOk, kInvalidConfig };

class AttitudeController {
 public:
  //! Inertia from Eq. 2, torque limits from Eqs. 16-17 (P_peak, Eq. 4), gains from config.
  ControllerStatus init(const pixel_scheduler::SpacecraftConfig& sc,
                        const ControllerConfig& config);

  ControllerOutput update(const ControllerInput& in) const;

  const Eigen::Vector3d& inertia_kg_m2() const { return inertia_kg_m2_; }
  double torque_limit_z_nm() const { return limit_z_nm_; }
  double torque_limit_xy_nm() const { return limit_xy_nm_; }

 private:
  Eigen::Vector3d inertia_kg_m2_ = Eigen::Vector3d::Ones();
  Eigen::Vector3d kp_nm_rad_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d kd_nm_s_rad_ = Eigen::Vector3d::Zero();
  double limit_z_nm_ = 0.0, limit_xy_nm_ = 0.0;
  double deadband_rad_ = 0.0;
};

}  // namespace pixelrig::hexsat_attitude
