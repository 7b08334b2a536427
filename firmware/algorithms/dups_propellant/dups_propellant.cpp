// dups_propellant: the side-by-side propellant budget (see dups_propellant.hpp).
#include "dups_propellant.hpp"

#include <cmath>
#include <limits>

namespace pixelrig::dups_propellant {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Side k's index after the body turns by turn_steps: it takes the place of side k + steps
// in the flight frame, so its alignment is that of the side it replaces (see the header).
std::size_t place_after_turn(std::size_t side, int turn_steps) {
  const int n = static_cast<int>(kSides);
  return static_cast<std::size_t>(((static_cast<int>(side) + turn_steps) % n + n) % n);
}

}  // namespace

PropellantBudget budget(const PixelTable& table) {
  PropellantBudget b{};
  const pixel_scheduler::SpacecraftConfig& sc = table.spacecraft();
  const double impulse_per_kg = sc.thrust_to_power_n_w / sc.mass_flow_per_power_kg_s_w;
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (!table.usable(i)) continue;
    const pixel_scheduler::Pixel& p = table.pixel(i);
    const double kg = p.fuel_kg;
    b.propellant_kg += kg;
    if (table.line(p.line).kind != pixel_scheduler::LineKind::kEdgeHalfSide) {
      b.facesheet_impulse_n_s += kg * impulse_per_kg;
      continue;
    }
    SideBudget& side = b.sides[p.line / 2];
    side.usable_pixels = static_cast<std::uint16_t>(side.usable_pixels + 1);
    side.propellant_kg += kg;
    side.half_impulse_n_s[p.line % 2] += kg * impulse_per_kg;
  }
  for (SideBudget& side : b.sides) {
    side.impulse_n_s = side.half_impulse_n_s[0] + side.half_impulse_n_s[1];
    b.edge_impulse_n_s += side.impulse_n_s;
  }
  return b;
}

double side_alignment(std::size_t side, const Eigen::Vector3d& v_hat_b) {
  const double angle = kPi / 3.0 * static_cast<double>(side);
  return -(std::cos(angle) * v_hat_b.x() + std::sin(angle) * v_hat_b.y());
}

std::size_t aft_side(const Eigen::Vector3d& v_hat_b) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < kSides; ++k) {
    if (side_alignment(k, v_hat_b) > side_alignment(best, v_hat_b)) best = k;
  }
  return best;
}

double along_track_impulse_n_s(const PropellantBudget& b, const Eigen::Vector3d& v_hat_b,
                               int turn_steps) {
  double a = 0.0;
  for (std::size_t k = 0; k < kSides; ++k) {
    const double c = side_alignment(place_after_turn(k, turn_steps), v_hat_b);
    if (c > 0.0) a += c * b.sides[k].impulse_n_s;
  }
  return a;
}

TurnChoice best_turn(const PropellantBudget& b, const Eigen::Vector3d& v_hat_b) {
  const double now = along_track_impulse_n_s(b, v_hat_b, 0);
  TurnChoice best{0, now, now};
  const double tie = 1e-9 * b.edge_impulse_n_s;
  // In order of |steps|, so that a later candidate must beat an earlier one by more than
  // the tie margin.
  const int order[] = {1, -1, 2, -2, 3};
  for (int steps : order) {
    const double a = along_track_impulse_n_s(b, v_hat_b, steps);
    if (a > best.impulse_n_s + tie) {
      best.steps = steps;
      best.impulse_n_s = a;
    }
  }
  return best;
}

double endurance_s(double impulse_n_s, double drag_n) {
  if (!(impulse_n_s > 0.0)) return 0.0;
  if (!(drag_n > 0.0)) return std::numeric_limits<double>::infinity();
  return impulse_n_s / drag_n;
}

}  // namespace pixelrig::dups_propellant
