// forces: drag and SRP per facet against the textbook flat-plate results
// (Montenbruck & Gill 2000 Eqs. 3.75 and 3.97) (Sentman's C_D is tested in
// firmware/algorithms/free_molecular_drag).
#include <gtest/gtest.h>

#include <cmath>

#include "forces/forces.hpp"

using namespace pixelrig::plant;

namespace {
spacecraft_geometry::SpacecraftGeometry cube(double rs = 0.0, double rd = 0.0,
                                             const Eigen::Vector3d& com = Eigen::Vector3d::Zero()) {
  spacecraft_geometry::SurfaceCoefficients s;
  s.drag_coefficient = 2.2;
  s.specular_reflectivity = rs;
  s.diffuse_reflectivity = rd;
  return spacecraft_geometry::make_cube(0.1, false, s, com);
}
}  // namespace

TEST(Forces, FlatPlateDragFaceOnAndTumbling) {
  const forces::Flow flow{1.0e-12, 1000.0, 2.66e-26};
  const Eigen::Vector3d v(7600.0, 0.0, 0.0);
  const forces::Wrench w = forces::aerodynamic_wrench(cube(), v, flow, {});
  EXPECT_NEAR(w.force_n.x(), -0.5 * 1e-12 * 7600.0 * 7600.0 * 2.2 * 0.01, 1e-20);
  EXPECT_NEAR(w.force_n.tail<2>().norm(), 0.0, 1e-25);
  EXPECT_NEAR(w.torque_n_m.norm(), 0.0, 1e-25);  // symmetric: no torque
  const Eigen::Vector3d diag = Eigen::Vector3d(1, 1, 1).normalized() * 7600.0;
  const forces::Wrench wd = forces::aerodynamic_wrench(cube(), diag, flow, {});
  EXPECT_NEAR(wd.force_n.norm(), 0.5 * 1e-12 * 7600.0 * 7600.0 * 2.2 * std::sqrt(3.0) * 0.01, 1e-18);
}

TEST(Forces, DragTorqueFromAnOffsetCentreOfMass) {
  const Eigen::Vector3d com(0.0, 0.01, 0.0);  // CoM 1 cm towards +y
  const forces::Flow flow{1.0e-12, 1000.0, 2.66e-26};
  const forces::Wrench w = forces::aerodynamic_wrench(cube(0, 0, com), Eigen::Vector3d(7600.0, 0, 0), flow, {});
  // Only the +x facet faces the flow; its centre of pressure is at (0.05, -0.01, 0) from
  // the CoM, so tau = r x F = (0, 0, -r_y F_x).
  EXPECT_NEAR(w.torque_n_m.z(), 0.01 * w.force_n.x(), 1e-22);
  EXPECT_LT(w.torque_n_m.z(), 0.0);
}

TEST(Forces, SolarRadiationOnAbsorbingAndSpecularFaces) {
  const double p = 4.56e-6;
  const Eigen::Vector3d s_hat = Eigen::Vector3d::UnitX();
  const forces::Wrench absorbing = forces::solar_radiation_wrench(cube(), s_hat, p);
  EXPECT_NEAR(absorbing.force_n.x(), -p * 0.01, 1e-20);
  const forces::Wrench mirror = forces::solar_radiation_wrench(cube(1.0, 0.0), s_hat, p);
  EXPECT_NEAR(mirror.force_n.x(), -2.0 * p * 0.01, 1e-20);
  const forces::Wrench diffuse = forces::solar_radiation_wrench(cube(0.0, 1.0), s_hat, p);
  EXPECT_NEAR(diffuse.force_n.x(), -p * 0.01 * (1.0 + 2.0 / 3.0), 1e-20);
  EXPECT_NEAR(forces::solar_pressure_n_m2(1.495978707e11 * 2.0, p), p / 4.0, 1e-20);
}
