// dups_propellant: what the HexSat's DuPS can still deliver along track, side by side
// (docs/physics.md section 2, "Propellant endurance"). OS-free, no heap.
//
// Why per side: drag compensation fires the edge pixels, and an edge pixel on side k
// thrusts -n_k (pixel_layout.hpp), so its impulse counts along the flight direction v only
// at cos(angle(-n_k, v)): fully on the side that faces aft (n_k = -v), at cos 60 deg on its
// two neighbours (whose cross-track parts cancel when both fire), and not at all on the
// three sides that face forward. A pixel always delivers J = T_p m_pixel / mdot_f whatever
// its power, so the along-track impulse left is
//
//   A(v) = sum_k max(0, -n_k . v_hat) J_k,   J_k = T_p (usable fuel on side k) / mdot_f.
//
// At s = 0.8 m a side holds 88 edge pixels (0.67 N s) and the plate 4.0 N s; flown with
// one side aft and never turned, A is at most 0.67 + 2 x 0.5 x 0.67 = 1.34 N s, a third of
// the plate. Turning the plate in yaw by 60 deg steps brings each side in turn to face aft
// (wear levelling): spent that way the along-track impulse is the sum of all J_k, the
// levelled figure. A turn of m steps turns the body by m x 60 deg about +z, which moves the
// flight direction, seen in the body, by -m x 60 deg: side k then sits where side k + m sat.
//
// The endurance is the impulse over the drag it must balance (seconds): what the ground
// and fsw compare with an orbit.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>

#include "pixel_layout.hpp"

namespace pixelrig::dups_propellant {

using pixel_scheduler::kSides;
using pixel_scheduler::PixelTable;

//! One side's edge pixels that can still fire (healthy and holding fuel).
struct SideBudget {
  std::uint16_t usable_pixels;  //!< [pixels]
  double propellant_kg;         //!< [kg] fuel of the usable pixels
  double impulse_n_s;           //!< [N s] J_k = T_p propellant / mdot_f
  //! [N s] of which on the half-side that turns the body +z (index 0) and -z (index 1):
  //! a side can hold yaw alone only while both halves have fuel.
  std::array<double, 2> half_impulse_n_s;
};

struct PropellantBudget {
  std::array<SideBudget, kSides> sides;
  double edge_impulse_n_s;       //!< [N s] all usable edge pixels: the levelled figure
  double facesheet_impulse_n_s;  //!< [N s] all usable facesheet pixels (attitude only)
  double propellant_kg;          //!< [kg] every usable pixel, edges and facesheets
};

//! Sums the table's usable pixels per side and per face. O(pixels).
PropellantBudget budget(const PixelTable& table);

//! [-] -n_k . v_hat: side k's thrust direction against the unit flight direction v_hat_b
//! (body frame), 1 when it faces aft, negative when it faces forward.
double side_alignment(std::size_t side, const Eigen::Vector3d& v_hat_b);

//! The side that faces aft most nearly (largest side_alignment).
std::size_t aft_side(const Eigen::Vector3d& v_hat_b);

//! [N s] A(v) above, with the body first turned by turn_steps x 60 deg about +z (0: as it
//! flies now). v_hat_b a unit vector; its out-of-plane part lowers every cosine, as it
//! should (edge pixels thrust in plane).
double along_track_impulse_n_s(const PropellantBudget& b, const Eigen::Vector3d& v_hat_b,
                               int turn_steps = 0);

//! [N s] sum_k J_k: the along-track impulse if every side is spent while it faces aft.
inline double levelled_impulse_n_s(const PropellantBudget& b) { return b.edge_impulse_n_s; }

struct TurnChoice {
  int steps;              //!< -2 .. 3 (60 deg each, about +z; the short way, 3 = 180 deg)
  double impulse_n_s;     //!< [N s] A after the turn
  double now_n_s;         //!< [N s] A as flown now (steps = 0)
};

//! The turn that puts most along-track impulse aft: the largest A over -2 .. 3 steps, the
//! smallest |steps| on a tie (within 1e-9 of the plate's impulse), so a full plate never
//! turns.
TurnChoice best_turn(const PropellantBudget& b, const Eigen::Vector3d& v_hat_b);

//! [s] impulse / drag; +infinity with no drag (<= 0 or NaN), 0 with no impulse.
double endurance_s(double impulse_n_s, double drag_n);

}  // namespace pixelrig::dups_propellant
