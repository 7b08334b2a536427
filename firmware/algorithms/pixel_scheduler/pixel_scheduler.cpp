// pixel_scheduler: least-power pixel firings for a demanded force and torque (see
// pixel_scheduler.hpp for the formulation and its properties).
#include "pixel_scheduler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pixelrig::pixel_scheduler {
namespace {

constexpr double kArmTieBreak = 1e-5;   // cost per unit arm ratio: short arms for pure force
constexpr double kUseTieBreak = 1e-7;   // cost per used fraction: least-used first
constexpr double kFractionTolerance = 1e-9;
constexpr double kMinImpulse = 1e-12;   // of the cycle's unit impulse: rounding, not a firing
constexpr double kBoundHit = 1e-9;      // relative: a candidate at its bound
constexpr int kMaxExclusionRounds = 4;  // simultaneity: re-plans without a line
constexpr Eigen::Index kPowerRow = 6;
constexpr double kSlackCost = 100.0;    // per unit impulse of in-plane force off the target
constexpr double kSlackTolerance = 1e-9;  // relative: a plan with more slack than another

bool part_is_zero(const Eigen::Matrix<double, 6, 1>& w, int part) {
  return w.segment<3>(3 * part).isZero(0.0);
}

}  // namespace

InitStatus PixelScheduler::init(const SchedulerConfig& config) {
  config_ = config;
  switch (table_.build(config.spacecraft)) {
    case LayoutStatus::kOk: break;
    case LayoutStatus::kInvalidSpacecraft: return InitStatus::kInvalidSpacecraft;
    case LayoutStatus::kTooManyPixels: return InitStatus::kTooManyPixels;
    case LayoutStatus::kNoPixels: return InitStatus::kNoPixels;
  }
  if (config.max_simultaneous_pixels < 1 || config.max_simultaneous_pixels > kMaxFirings ||
      !std::isfinite(config.pixel_power_max_w) || !(config.pixel_power_max_w > 0.0) ||
      !(config.delivery_tolerance > 0.0 && config.delivery_tolerance <= 0.1) ||
      !std::isfinite(config.in_plane_force_slack_n) || !(config.in_plane_force_slack_n >= 0.0)) {
    return InitStatus::kInvalidScheduler;
  }
  std::size_t s = 0;
  for (std::size_t l = 0; l < kLines; ++l) {
    const Line& ln = table_.line(l);
    const auto first = ln.first;
    const auto end = static_cast<std::uint16_t>(ln.first + ln.count);
    if (ln.kind == LineKind::kEdgeHalfSide) {
      segments_[s++] = Segment{first, end, first, end, 0};
    } else {
      const auto brk = static_cast<std::uint16_t>(ln.first + ln.segment_break);
      segments_[s++] = Segment{first, brk, first, brk, 1};
      segments_[s++] = Segment{brk, end, brk, end, 1};
    }
  }
  return InitStatus::kOk;
}

void PixelScheduler::set_pixel_health(std::size_t pixel, PixelHealth health) {
  if (pixel < table_.size()) table_.set_health(pixel, health);
}

void PixelScheduler::set_pixel_fuel_kg(std::size_t pixel, double fuel_kg) {
  if (pixel < table_.size()) table_.set_fuel_kg(pixel, fuel_kg);
}

bool PixelScheduler::usable(std::size_t pixel) const {
  return table_.usable(pixel) && !(excluded_lines_ >> table_.pixel(pixel).line & 1u);
}

bool PixelScheduler::take(std::size_t segment, bool front) {
  Segment& g = segments_[segment];
  if (candidate_count_ >= kMaxCandidates) return false;
  std::uint16_t pixel;
  if (front) {
    while (g.lo < g.hi && !usable(g.lo)) ++g.lo;
    if (g.lo >= g.hi) return false;
    pixel = g.lo++;
  } else {
    while (g.hi > g.lo && !usable(static_cast<std::size_t>(g.hi - 1))) --g.hi;
    if (g.hi <= g.lo) return false;
    pixel = --g.hi;
  }
  candidates_[candidate_count_] =
      Candidate{pixel, static_cast<std::uint8_t>(segment), front, g.part};
  upper_n_s_[candidate_count_] = std::min(table_.remaining_impulse_n_s(pixel), pixel_cap_n_s_);
  ++candidate_count_;
  return true;
}

void PixelScheduler::start_candidates() {
  candidate_count_ = 0;
  for (std::size_t s = 0; s < kSegments; ++s) {
    segments_[s].lo = segments_[s].first;
    segments_[s].hi = segments_[s].end;
  }
  for (std::size_t s = 0; s < kSegments; ++s) {
    take(s, true);
    take(s, false);
  }
}

void PixelScheduler::column(std::size_t c, Eigen::Matrix<double, 7, 1>* out) const {
  const std::size_t p = candidates_[c].pixel;
  const double s = config_.spacecraft.side_length_m;
  const Eigen::Vector3d& d = table_.thrust_direction_b(p);
  const Eigen::Vector3d arm = table_.torque_arm_b_m(p) / s;
  out->setZero();
  if (candidates_[c].part == 0) {
    (*out) << d.x(), d.y(), arm.z(), 0.0, 0.0, 0.0, 1.0;
  } else {
    (*out) << 0.0, 0.0, 0.0, d.z(), arm.x(), arm.y(), 1.0;
  }
}

LpResult PixelScheduler::solve_assembled(LpKind kind, int part, const Wrench& target,
                                         double budget) {
  // LP units: impulses in unit_n_s_ (the cycle's largest demanded component), so that b
  // and A are of order one. The power budget is capped where it cannot bind (every
  // solution uses far less), keeping the slack of order one too.
  const double u = unit_n_s_;
  const double budget_cap = 1e4 * (1.0 + target.lpNorm<1>() / u);
  const double b_power = std::min(budget / u, budget_cap);
  const bool all_rows = kind != LpKind::kMaxFractionPart;
  const Eigen::Index rows = all_rows ? 7 : 3;
  const Eigen::Index row0 = all_rows ? 0 : 3 * part;  // first wrench row used

  Eigen::Index cols = 0;
  for (std::size_t c = 0; c < candidate_count_; ++c) {
    if (all_rows || candidates_[c].part == part) lp_column_[static_cast<std::size_t>(cols++)] =
        static_cast<std::int16_t>(c);
  }
  const Eigen::Index first_extra = cols;
  if (all_rows) lp_column_[static_cast<std::size_t>(cols++)] = kSlackColumn;
  const double force_slack = config_.in_plane_force_slack_n * cycle_s_ / (std::sqrt(2.0) * u);
  // The slack is offered wherever the in-plane rows are: the fraction LPs then find how much
  // of the demand the pixels can give within it, so a torque too large for the slack is
  // scaled to what it allows, not dropped.
  if (force_slack > 0.0 && (all_rows || part == 0)) {
    for (int k = 0; k < kForceSlackColumns; ++k) {
      lp_column_[static_cast<std::size_t>(cols++)] = static_cast<std::int16_t>(kForceSlackColumn - k);
    }
  }
  if (kind != LpKind::kMinEnergy) lp_column_[static_cast<std::size_t>(cols++)] = kAlphaColumn;
  lp_columns_ = cols;
  if (!lp_.reset(rows, cols)) return LpResult::kIterationLimit;

  const double s_half = 0.5 * config_.spacecraft.side_length_m;
  Eigen::Matrix<double, 7, 1> a;
  for (Eigen::Index j = 0; j < first_extra; ++j) {
    const auto c = static_cast<std::size_t>(lp_column_[static_cast<std::size_t>(j)]);
    column(c, &a);
    for (Eigen::Index r = 0; r < rows; ++r) {
      lp_.a(r, j) = all_rows ? a(r) : a(row0 + r);
    }
    lp_.upper(j) = upper_n_s_[c] / u;
    if (kind == LpKind::kMinEnergy) {
      const std::size_t p = candidates_[c].pixel;
      const double arm_ratio =
          candidates_[c].part == 0
              ? std::abs(table_.torque_arm_b_m(p).z()) / s_half
              : table_.pixel(p).position_b_m.head<2>().norm() / (2.0 * s_half);
      const double used = 1.0 - table_.pixel(p).fuel_kg / config_.spacecraft.pixel_mass_kg;
      lp_.cost(j) = 1.0 + kArmTieBreak * arm_ratio + kUseTieBreak * used;
    }
  }
  for (Eigen::Index j = first_extra; j < cols; ++j) {
    const std::int16_t code = lp_column_[static_cast<std::size_t>(j)];
    if (code == kSlackColumn) {
      lp_.a(kPowerRow, j) = 1.0;
    } else if (code <= kForceSlackColumn) {
      // A x + (+-1) s = b: the firings deliver b -+ s on the F_x or F_y row.
      const int k = kForceSlackColumn - code;
      lp_.a(k / 2, j) = (k % 2 == 0) ? 1.0 : -1.0;
      lp_.upper(j) = force_slack;
      if (kind == LpKind::kMinEnergy) lp_.cost(j) = kSlackCost;
    } else {  // alpha: A x - alpha b = 0
      for (Eigen::Index r = 0; r < (all_rows ? 6 : 3); ++r) {
        lp_.a(r, j) = -target(row0 + r) / u;
      }
      lp_.upper(j) = 1.0;
      lp_.cost(j) = -1.0;
    }
  }
  if (kind == LpKind::kMinEnergy) {
    for (Eigen::Index r = 0; r < 6; ++r) lp_.b(r) = target(r) / u;
  }
  if (all_rows) lp_.b(kPowerRow) = b_power;
  return lp_.solve();
}

LpResult PixelScheduler::run_lp(LpKind kind, int part, const Wrench& target, double budget) {
  // Column generation: a candidate at its bound may leave demand to its segment's next
  // pixel inwards; add it and solve again (bounded by the candidate capacity).
  LpResult r = LpResult::kIterationLimit;
  for (std::size_t round = 0; round <= kMaxCandidates; ++round) {
    r = solve_assembled(kind, part, target, budget);
    if (r != LpResult::kOptimal && r != LpResult::kInfeasible) return r;
    bool added = false;
    for (Eigen::Index j = 0; j < lp_columns_; ++j) {
      const std::int16_t c = lp_column_[static_cast<std::size_t>(j)];
      if (c < 0) continue;
      const double ub = static_cast<const LinearProgram&>(lp_).upper(j);
      if (ub > 0.0 && lp_.x(j) >= ub * (1.0 - kBoundHit)) {
        const Candidate& cand = candidates_[static_cast<std::size_t>(c)];
        added = take(cand.segment, cand.from_front) || added;
      }
    }
    if (!added) return r;
  }
  return r;
}

void PixelScheduler::solve_cycle(const Wrench& demand, double budget, Solution* out) {
  out->count = 0;
  out->infeasible[0] = out->infeasible[1] = false;
  out->part_fraction[0] = out->part_fraction[1] = 1.0;
  out->power_fraction = 1.0;
  out->force_slack_n.setZero();
  out->capacity_limited = out->power_limited = out->failed = false;
  start_candidates();

  Wrench target = demand;
  LpResult r = run_lp(LpKind::kMinEnergy, -1, target, budget);
  if (r == LpResult::kInfeasible) {
    // Something binds: find, per part, how much of its direction the pixels can give
    // (infeasible when nothing), then how much of the rest the power allows.
    for (int part = 0; part < 2; ++part) {
      if (part_is_zero(target, part)) continue;
      r = run_lp(LpKind::kMaxFractionPart, part, target, 0.0);
      if (r != LpResult::kOptimal) {
        out->failed = true;
        return;
      }
      const double alpha = lp_.x(lp_columns_ - 1);
      if (alpha <= kFractionTolerance) {
        out->infeasible[part] = true;
        out->part_fraction[part] = 0.0;
        target.segment<3>(3 * part).setZero();
      } else if (alpha < 1.0 - kFractionTolerance) {
        out->capacity_limited = true;
        out->part_fraction[part] = alpha;
        target.segment<3>(3 * part) *= alpha;
      }
    }
    if (target.isZero(0.0)) return;
    r = run_lp(LpKind::kMaxFractionPower, -1, target, budget);
    if (r != LpResult::kOptimal) {
      out->failed = true;
      return;
    }
    const double alpha = std::min(1.0, lp_.x(lp_columns_ - 1));
    if (alpha < 1.0 - kFractionTolerance) {
      out->power_limited = true;
      out->power_fraction = alpha;
    }
    if (alpha <= kFractionTolerance) {
      out->power_fraction = 0.0;
      return;
    }
    target *= alpha;
    r = run_lp(LpKind::kMinEnergy, -1, target, budget);
    if (r == LpResult::kInfeasible) {  // on the boundary of feasibility: back off rounding
      target *= 1.0 - 1e-7;
      r = run_lp(LpKind::kMinEnergy, -1, target, budget);
    }
  }
  if (r != LpResult::kOptimal) {
    out->failed = true;
    return;
  }
  for (Eigen::Index j = 0; j < lp_columns_; ++j) {
    const std::int16_t c = lp_column_[static_cast<std::size_t>(j)];
    if (c <= kForceSlackColumn) {  // the firings deliver target - (+-s): off by -+s
      const int k = kForceSlackColumn - c;
      out->force_slack_n(k / 2) += ((k % 2 == 0) ? -1.0 : 1.0) * lp_.x(j) * unit_n_s_ / cycle_s_;
      continue;
    }
    if (c < 0 || !(lp_.x(j) > kMinImpulse)) continue;
    out->candidates[out->count] = candidates_[static_cast<std::size_t>(c)];
    out->impulse_n_s[out->count] = lp_.x(j) * unit_n_s_;
    ++out->count;
  }
}

bool PixelScheduler::worse(const Solution& a, const Solution& b) {
  if (a.failed && !b.failed) return true;
  for (int p = 0; p < 2; ++p) {
    if (a.infeasible[p] && !b.infeasible[p]) return true;
    if (a.part_fraction[p] < b.part_fraction[p] - kFractionTolerance) return true;
  }
  if (a.power_fraction < b.power_fraction - kFractionTolerance) return true;
  // Fewer pixels never buy a plan further off the in-plane target.
  return a.force_slack_n.norm() > b.force_slack_n.norm() * (1.0 + kSlackTolerance) + 1e-15;
}

const Schedule& PixelScheduler::schedule(const Demand& demand) {
  schedule_.count = 0;
  ScheduleStatus& st = schedule_.status;
  st.demand_met = st.invalid_demand = st.infeasible_in_plane = st.infeasible_out_of_plane =
      st.saturated_capacity = st.saturated_power = st.saturated_simultaneous =
          st.solver_failed = false;
  st.in_plane_fraction = st.out_of_plane_fraction = 0.0;
  st.misalignment_rad = st.power_w = st.energy_j = 0.0;
  st.force_target_b_n = demand.force_b_n;
  st.force_delivered_b_n.setZero();
  st.torque_delivered_b_nm.setZero();
  st.force_slack_b_n.setZero();

  if (!demand.force_b_n.allFinite() || !demand.torque_b_nm.allFinite() ||
      !std::isfinite(demand.power_available_w) || !(demand.power_available_w >= 0.0) ||
      !std::isfinite(demand.cycle_s) || !(demand.cycle_s > 0.0) || table_.size() == 0) {
    st.invalid_demand = true;
    st.force_target_b_n.setZero();
    return schedule_;
  }
  const SpacecraftConfig& sc = config_.spacecraft;
  const double dt = demand.cycle_s;
  const double s = sc.side_length_m;
  cycle_s_ = dt;
  pixel_cap_n_s_ = sc.thrust_to_power_n_w * config_.pixel_power_max_w * dt;

  // In-plane mode. kSingleSide: the side whose thrust direction is nearest u, at
  // |F_u| / cos(delta) (Eq. 1).
  Eigen::Vector3d force = demand.force_b_n;
  const Eigen::Vector2d f_plane = force.head<2>();
  if (config_.in_plane_mode == InPlaneMode::kSingleSide && f_plane.norm() > 0.0) {
    const Eigen::Vector2d u = f_plane.normalized();
    double best_cos = -2.0;
    Eigen::Vector2d best_dir = u;
    for (std::size_t k = 0; k < kSides; ++k) {
      const Eigen::Vector2d d = table_.line(2 * k).thrust_direction_b.head<2>();
      if (d.dot(u) > best_cos) {
        best_cos = d.dot(u);
        best_dir = d;
      }
    }
    best_cos = std::min(1.0, best_cos);
    st.misalignment_rad = std::acos(best_cos);
    force.head<2>() = best_dir * (f_plane.norm() / best_cos);
  }
  st.force_target_b_n = force;
  target_torque_ = demand.torque_b_nm;

  Wrench b;
  b << force.x() * dt, force.y() * dt, demand.torque_b_nm.z() * dt / s, force.z() * dt,
      demand.torque_b_nm.x() * dt / s, demand.torque_b_nm.y() * dt / s;
  unit_n_s_ = b.lpNorm<Eigen::Infinity>();
  if (!(unit_n_s_ > 0.0)) {  // nothing demanded
    st.demand_met = true;
    st.in_plane_fraction = st.out_of_plane_fraction = 1.0;
    return schedule_;
  }
  const double budget_n_s = sc.thrust_to_power_n_w * demand.power_available_w * dt;

  excluded_lines_ = 0;
  solve_cycle(b, budget_n_s, &current_);
  bool truncate = false;
  // Too many pixels at once. Symmetric alternatives of equal power often differ in how many
  // pixels they fire (a pure z torque from a pair of opposite sides, or from three sides
  // at 120 deg): plan again without one firing's line at a time, keeping the plan that
  // fires fewest pixels while delivering as much. Bounded: kMaxExclusionRounds rounds of at
  // most kMaxFirings + 1 trials; only when the limit is hit.
  for (int round = 0; round < kMaxExclusionRounds &&
                      current_.count > config_.max_simultaneous_pixels && !current_.failed;
       ++round) {
    const std::uint32_t base = excluded_lines_;
    std::uint32_t best_mask = base;
    best_ = current_;
    for (std::size_t i = 0; i < current_.count && i <= kMaxFirings; ++i) {
      const std::uint32_t bit = 1u << table_.pixel(current_.candidates[i].pixel).line;
      if (base & bit) continue;
      excluded_lines_ = base | bit;
      solve_cycle(b, budget_n_s, &trial_);
      if (!worse(trial_, current_) && trial_.count < best_.count) {
        best_ = trial_;
        best_mask = excluded_lines_;
      }
    }
    excluded_lines_ = best_mask;
    if (best_mask == base) break;  // no line can go without losing delivery
    current_ = best_;
  }
  if (current_.count > config_.max_simultaneous_pixels) truncate = true;
  finish(current_, truncate);
  return schedule_;
}

void PixelScheduler::finish(const Solution& sol, bool truncate) {
  ScheduleStatus& st = schedule_.status;
  const SpacecraftConfig& sc = config_.spacecraft;
  const double dt = cycle_s_;
  st.solver_failed = sol.failed;
  st.infeasible_in_plane = sol.infeasible[0];
  st.infeasible_out_of_plane = sol.infeasible[1];
  st.saturated_capacity = sol.capacity_limited;
  st.saturated_power = sol.power_limited;
  st.saturated_simultaneous = truncate;
  st.in_plane_fraction = sol.part_fraction[0] * sol.power_fraction;
  st.force_slack_b_n << sol.force_slack_n, 0.0;
  st.out_of_plane_fraction = sol.part_fraction[1] * sol.power_fraction;

  // Firings: all of them, or the largest max_simultaneous_pixels.
  std::array<std::uint8_t, kMaxCandidates> keep{};
  const std::size_t limit = config_.max_simultaneous_pixels;
  if (!truncate) {
    for (std::size_t i = 0; i < sol.count; ++i) keep[i] = 1;
  } else {
    for (std::size_t n = 0; n < limit; ++n) {
      std::size_t best = kMaxCandidates;
      for (std::size_t i = 0; i < sol.count; ++i) {
        if (!keep[i] && (best == kMaxCandidates || sol.impulse_n_s[i] > sol.impulse_n_s[best])) {
          best = i;
        }
      }
      if (best == kMaxCandidates) break;
      keep[best] = 1;
    }
  }

  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  double power = 0.0;
  for (std::size_t i = 0; i < sol.count && schedule_.count < kMaxFirings; ++i) {
    if (!keep[i]) continue;
    const std::size_t p = sol.candidates[i].pixel;
    const double power_w = sol.impulse_n_s[i] / (sc.thrust_to_power_n_w * dt);
    schedule_.firings[schedule_.count++] =
        Firing{static_cast<std::uint16_t>(p), power_w, dt};
    // Cycle-mean force and torque of this firing, from what is commanded.
    const Eigen::Vector3d f = sc.thrust_to_power_n_w * power_w * table_.thrust_direction_b(p);
    force += f;
    torque += table_.pixel(p).position_b_m.cross(f);
    power += power_w;
    // Commanded bookkeeping: mdot_f P d.
    table_.consume_fuel_kg(p, sc.mass_flow_per_power_kg_s_w * power_w * dt);
  }
  st.force_delivered_b_n = force;
  st.torque_delivered_b_nm = torque;
  st.power_w = power;
  st.energy_j = power * dt;

  // demand_met: delivered == target on (F, tau/s), relative.
  const double s = sc.side_length_m;
  Wrench want, got;
  want << st.force_target_b_n, target_torque_ / s;
  got << force, torque / s;
  st.demand_met = !st.solver_failed && (got - want).norm() <= config_.delivery_tolerance *
                                                                  want.norm();
}

}  // namespace pixelrig::pixel_scheduler
