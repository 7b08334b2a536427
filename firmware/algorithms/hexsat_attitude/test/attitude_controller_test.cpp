// attitude_controller_test: the HexSat's mass properties (Eq. 2), the control law's feed-
// forward and PD terms, the Eqs. 16-17 saturation, and closed-loop runs on a simulated rigid
// body (RK4, 10 Hz zero-order-hold control): convergence to Nadir pointing, tracking through
// an AGT window, recovery from a saturating error. Bounds are stated per test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dups_capability.hpp"
#include "frames/lvlh.hpp"
#include "heap_guard.hpp"
#include "hexsat_attitude.hpp"
#include "hexsat_test_support.hpp"

namespace {

using namespace pixelrig::hexsat_attitude;
using namespace pixelrig::hexsat_attitude::test_support;
using Eigen::Quaterniond;
using Eigen::Vector3d;

const ControllerConfig kGains{0.05, 0.9};  // the mission YAML's figures (*assumed* there)

TEST(RigidBody, InertiaIsEq2) {
  // Eq. 2 against a midpoint-rule integration over the hexagon (plate of thickness t, the
  // t^2/12 term analytic): 1e-4 relative with a 2000 x 2000 grid.
  const auto sc = physics_md_spacecraft(0.55);
  const double s = sc.side_length_m, t = sc.thickness_m, rho = sc.plate_density_kg_m3;
  const double a = std::sqrt(3.0) / 2 * s;
  const int n = 2000;
  const double hx = 2 * a / n, hy = 2 * s / n;
  double m = 0, ixx = 0, izz = 0;
  for (int i = 0; i < n; ++i) {
    const double x = -a + (i + 0.5) * hx;
    for (int j = 0; j < n; ++j) {
      const double y = -s + (j + 0.5) * hy;
      bool inside = true;
      for (int k = 0; k < 6; ++k) {
        if (x * std::cos(kPi / 3 * k) + y * std::sin(kPi / 3 * k) > a) inside = false;
      }
      if (!inside) continue;
      const double dm = rho * t * hx * hy;
      m += dm;
      ixx += dm * (y * y + t * t / 12);
      izz += dm * (x * x + y * y);
    }
  }
  const Vector3d inertia = principal_inertia_kg_m2(sc);
  EXPECT_NEAR(plate_mass_kg(sc), m, 1e-4 * m);
  EXPECT_NEAR(inertia.x(), ixx, 1e-4 * ixx);
  EXPECT_NEAR(inertia.y(), inertia.x(), 0.0);
  EXPECT_NEAR(inertia.z(), izz, 1e-4 * izz);
}

TEST(AttitudeController, FeedForwardOnTheReferenceAndPdSigns) {
  const auto sc = physics_md_spacecraft(0.55);
  AttitudeController c;
  ASSERT_EQ(c.init(sc, kGains), ControllerStatus::kOk);
  const Vector3d inertia = c.inertia_kg_m2();
  AttitudeReference ref{Quaterniond(Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized())),
                        Vector3d(1e-3, -2e-3, 3e-3), Vector3d(1e-5, 2e-5, -3e-5)};
  // On the reference: tau = I omegadot_ref + omega x I omega exactly.
  ControllerOutput out = c.update({ref, ref.q_ib, ref.omega_b_rad_s});
  const Vector3d w = ref.omega_b_rad_s;
  const Vector3d want = inertia.cwiseProduct(ref.omega_dot_b_rad_s2) + w.cross(inertia.cwiseProduct(w));
  EXPECT_NEAR((out.torque_b_nm - want).norm(), 0.0, 1e-18);
  EXPECT_NEAR(out.attitude_error_rad, 0.0, 1e-15);
  EXPECT_FALSE(out.saturated);
  // Body turned +0.01 rad about its x from a still reference: restoring torque -Kp phi.
  ref = AttitudeReference{Quaterniond::Identity(), Vector3d::Zero(), Vector3d::Zero()};
  const Quaterniond q(Eigen::AngleAxisd(0.01, Vector3d::UnitX()));
  out = c.update({ref, q, Vector3d::Zero()});
  EXPECT_NEAR(out.torque_b_nm.x(), -inertia.x() * 0.05 * 0.05 * 0.01, 1e-15);
  EXPECT_NEAR(out.torque_b_nm.tail<2>().norm(), 0.0, 1e-18);
  // A rate error gets -Kd omega_e.
  out = c.update({ref, Quaterniond::Identity(), Vector3d(0, 0, 1e-3)});
  EXPECT_NEAR(out.torque_b_nm.z(), -inertia.z() * 2 * 0.9 * 0.05 * 1e-3, 1e-15);
  // Shortest path: a 350 deg error about z is -10 deg, so the torque is positive.
  out = c.update({ref, Quaterniond(Eigen::AngleAxisd(350.0 * kPi / 180, Vector3d::UnitZ())),
                  Vector3d::Zero()});
  EXPECT_GT(out.torque_b_nm.z(), 0.0);
  EXPECT_NEAR(out.attitude_error_rad, 10.0 * kPi / 180, 1e-12);
}

TEST(AttitudeController, SaturatesToEqs16And17AndSaysSo) {
  const auto sc = physics_md_spacecraft(0.55);
  AttitudeController c;
  ASSERT_EQ(c.init(sc, kGains), ControllerStatus::kOk);
  EXPECT_DOUBLE_EQ(c.torque_limit_z_nm(), pixelrig::pixel_scheduler::peak_torque_z_nm(sc));
  EXPECT_DOUBLE_EQ(c.torque_limit_xy_nm(), pixelrig::pixel_scheduler::peak_torque_xy_nm(sc));
  const AttitudeReference ref{Quaterniond::Identity(), Vector3d::Zero(), Vector3d::Zero()};
  const Quaterniond q(Eigen::AngleAxisd(2.5, Vector3d(1, 1, 2).normalized()));
  const ControllerOutput out = c.update({ref, q, Vector3d::Zero()});
  EXPECT_TRUE(out.saturated);
  EXPECT_LE(std::abs(out.torque_b_nm.z()), c.torque_limit_z_nm() * (1 + 1e-12));
  EXPECT_LE(out.torque_b_nm.head<2>().norm(), c.torque_limit_xy_nm() * (1 + 1e-12));
  // Scaled, not clipped per axis: same direction as the unsaturated demand.
  EXPECT_NEAR(out.torque_b_nm.normalized().dot(out.torque_unsaturated_b_nm.normalized()), 1.0, 1e-12);
  ControllerConfig bad = kGains;
  bad.damping_ratio = 0.0;
  EXPECT_EQ(c.init(sc, bad), ControllerStatus::kInvalidConfig);
}

TEST(AttitudeController, ThePdLeavesTheDeadbandAloneAndActsBeyondIt) {
  const auto sc = physics_md_spacecraft(0.55);
  ControllerConfig gains = kGains;
  gains.attitude_deadband_rad = 0.3 * kPi / 180;  // the mission YAML's figure
  AttitudeController c;
  ASSERT_EQ(c.init(sc, gains), ControllerStatus::kOk);
  const Vector3d inertia = c.inertia_kg_m2();
  const AttitudeReference still{Quaterniond::Identity(), Vector3d::Zero(), Vector3d::Zero()};
  const double kp_x = inertia.x() * 0.05 * 0.05;
  // 0.2 deg about x: inside, no torque at all; the error is still reported whole.
  ControllerOutput out = c.update({still, Quaterniond(Eigen::AngleAxisd(0.2 * kPi / 180, Vector3d::UnitX())),
                                   Vector3d::Zero()});
  EXPECT_EQ(out.torque_b_nm.norm(), 0.0);
  EXPECT_NEAR(out.attitude_error_rad, 0.2 * kPi / 180, 1e-15);
  // 1 deg: the PD on the 0.7 deg beyond the band, same axis.
  out = c.update({still, Quaterniond(Eigen::AngleAxisd(1.0 * kPi / 180, Vector3d::UnitX())), Vector3d::Zero()});
  EXPECT_NEAR(out.torque_b_nm.x(), -kp_x * 0.7 * kPi / 180, 1e-15);
  EXPECT_NEAR(out.torque_b_nm.tail<2>().norm(), 0.0, 1e-18);
  // Continuous at the edge: just outside it the torque is nearly nothing.
  out = c.update({still, Quaterniond(Eigen::AngleAxisd(0.3001 * kPi / 180, Vector3d::UnitX())), Vector3d::Zero()});
  EXPECT_NEAR(out.torque_b_nm.x(), -kp_x * 0.0001 * kPi / 180, 1e-15);
  // The damping and the feed-forward are not in the band: a rate error inside it is damped.
  out = c.update({still, Quaterniond::Identity(), Vector3d(0, 0, 1e-3)});
  EXPECT_NEAR(out.torque_b_nm.z(), -inertia.z() * 2 * 0.9 * 0.05 * 1e-3, 1e-15);
  gains.attitude_deadband_rad = -1e-3;
  EXPECT_EQ(c.init(sc, gains), ControllerStatus::kInvalidConfig);
}

// Closed loop: the controller at 10 Hz (zero-order hold), the body by RK4 at 50 Hz. The
// reference comes from the orbit state at each control instant.
struct ClosedLoop {
  AttitudeController controller;
  RigidBody body;
  double max_error_rad = 0, last_error_rad = 0;
  int saturated_cycles = 0;

  template <typename ReferenceAt>
  void run(ReferenceAt reference_at, double t0, double t1, double record_from, double dt = 0.1) {
    const int substeps = 5;
    for (double t = t0; t < t1 - 1e-9; t += dt) {
      const AttitudeReference ref = reference_at(t);
      const ControllerOutput out = controller.update({ref, body.q_ib, body.omega_b});
      if (out.saturated) ++saturated_cycles;
      if (t >= record_from) max_error_rad = std::max(max_error_rad, out.attitude_error_rad);
      last_error_rad = out.attitude_error_rad;
      for (int k = 0; k < substeps; ++k) body.step(out.torque_b_nm, dt / substeps);
    }
  }
};

TEST(AttitudeController, ConvergesToNadirPointingFromA30DegreeError) {
  // Circular 250 km orbit. Start 30 deg off and 0.4 deg/s off the reference; the loop is a
  // second-order system (omega_n 0.05 rad/s, zeta 0.9: e^-(zeta omega_n t) = 2e-12 after
  // 600 s), so after 600 s only discretisation is left: bound 1e-6 rad (0.2 arcsec).
  const OrbitConfig o = orbit(250e3, 0.0);
  const double n = mean_motion_rad_s(o);
  auto reference_at = [&](double t) {
    Vector3d r, v;
    state_at(o, n * t, &r, &v);
    return nadir_reference(pixelrig::frames::lvlh_from_state(r, v));
  };
  ClosedLoop loop;
  const auto sc = physics_md_spacecraft(0.55);
  ASSERT_EQ(loop.controller.init(sc, kGains), ControllerStatus::kOk);
  const AttitudeReference start = reference_at(0.0);
  loop.body = RigidBody{start.q_ib * Quaterniond(Eigen::AngleAxisd(30.0 * kPi / 180, Vector3d(1, 1, 1).normalized())),
                        start.omega_b_rad_s + Vector3d(0.005, -0.003, 0.004), loop.controller.inertia_kg_m2()};
  loop.run(reference_at, 0.0, 600.0, 600.0);
  EXPECT_LT(loop.last_error_rad, 1e-6);
  std::printf("nadir: error after 600 s %.3g rad, %d saturated cycles\n", loop.last_error_rad,
              loop.saturated_cycles);
}

TEST(AttitudeController, TracksTheAgtWindowWithinBound) {
  // On the AGT reference at theta = -2 deg, track through the +-2 deg window at 250 km
  // (alphadot up to 1.8 deg/s, alphaddot up to 6e-4 rad/s^2, well within Eq. 17's torque):
  // the feed-forward carries it; what is left is the zero-order hold's lag, an acceleration
  // error of about alphadddot dt / 2 that the PD holds at ~ alphadddot dt / (2 omega_n^2).
  // Bounds: 5e-4 rad (0.03 deg) at 10 Hz, and ten times less at 100 Hz (the lag scales
  // with the control period: it is the hold, not the law); no saturation.
  for (double e : {0.0, 0.02}) {
    const OrbitConfig o = orbit(250e3, e);
    const double w = 2.0 * kPi / 180.0;
    auto reference_at = [&](double t) {
      const double th = true_anomaly_at(o, t);
      Vector3d r, v;
      state_at(o, th, &r, &v);
      return agt_reference(pixelrig::frames::lvlh_from_state(r, v), agt_profile(o, th), th);
    };
    const double t0 = time_from_periapsis_s(o, -w), t1 = time_from_periapsis_s(o, w);
    for (double dt : {0.1, 0.01}) {
      ClosedLoop loop;
      ASSERT_EQ(loop.controller.init(physics_md_spacecraft(0.55), kGains), ControllerStatus::kOk);
      const AttitudeReference start = reference_at(t0);
      loop.body = RigidBody{start.q_ib, start.omega_b_rad_s, loop.controller.inertia_kg_m2()};
      loop.run(reference_at, t0, t1, t0, dt);
      EXPECT_LT(loop.max_error_rad, dt * 5e-3) << e << " " << dt;
      EXPECT_EQ(loop.saturated_cycles, 0);
      std::printf("AGT e = %.2f, control at %.0f Hz: window %.1f s, max error %.3g rad\n", e,
                  1 / dt, t1 - t0, loop.max_error_rad);
    }
  }
}

TEST(AttitudeController, RecoversFromASaturatingError) {
  // 150 deg off (the torque saturates at Eqs. 16-17 and says so); shortest path, the
  // loop settles: error below 1e-3 rad within 1500 s.
  const OrbitConfig o = orbit(250e3, 0.0);
  const double n = mean_motion_rad_s(o);
  auto reference_at = [&](double t) {
    Vector3d r, v;
    state_at(o, n * t, &r, &v);
    return nadir_reference(pixelrig::frames::lvlh_from_state(r, v));
  };
  ClosedLoop loop;
  ASSERT_EQ(loop.controller.init(physics_md_spacecraft(0.55), kGains), ControllerStatus::kOk);
  const AttitudeReference start = reference_at(0.0);
  loop.body = RigidBody{start.q_ib * Quaterniond(Eigen::AngleAxisd(150.0 * kPi / 180, Vector3d(0.3, -0.5, 1).normalized())),
                        start.omega_b_rad_s, loop.controller.inertia_kg_m2()};
  loop.run(reference_at, 0.0, 1500.0, 1500.0);
  EXPECT_GT(loop.saturated_cycles, 10);
  EXPECT_LT(loop.last_error_rad, 1e-3);
  std::printf("recovery: %d saturated cycles, error after 1500 s %.3g rad\n",
              loop.saturated_cycles, loop.last_error_rad);
}

TEST(AttitudeController, NoHeapPerCycle) {
  AttitudeController c;
  ASSERT_EQ(c.init(physics_md_spacecraft(0.8), kGains), ControllerStatus::kOk);
  const AttitudeReference ref{Quaterniond::Identity(), Vector3d(0, 1e-3, 0), Vector3d::Zero()};
  pixelrig::testing::HeapGuard guard;
  double sum = 0;
  for (int i = 0; i < 100; ++i) {
    sum += c.update({ref, Quaterniond(Eigen::AngleAxisd(0.01 * i, Vector3d::UnitY())),
                     Vector3d(0, 1e-3, 0)}).torque_b_nm.norm();
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_GT(sum, 0.0);
}

}  // namespace
