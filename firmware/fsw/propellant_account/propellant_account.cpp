// propellant_account: reconciliation, drag average and summary (see propellant_account.hpp).
#include "propellant_account.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pixelrig::fsw {

bool PropellantAccount::init(const PropellantAccountConfig& config, double pixel_mass_kg,
                             double mass_flow_per_w) {
  const bool ok = std::isfinite(config.mismatch_pct) && config.mismatch_pct >= 0.0 &&
                  std::isfinite(config.exhausted_below_n_s) && config.exhausted_below_n_s >= 0.0 &&
                  std::isfinite(config.drag_average_s) && config.drag_average_s > 0.0 &&
                  std::isfinite(pixel_mass_kg) && pixel_mass_kg > 0.0 && std::isfinite(mass_flow_per_w) &&
                  mass_flow_per_w > 0.0;
  if (!ok) return false;
  config_ = config;
  pixel_mass_kg_ = pixel_mass_kg;
  mass_flow_per_w_ = mass_flow_per_w;
  return true;
}

void PropellantAccount::record_cycle(const pixel_scheduler::Firing* firings, std::size_t count) noexcept {
  newest_ = (newest_ + 1) % kLeadCycles;
  const std::size_t n = std::min(count, recent_[newest_].size());
  for (std::size_t i = 0; i < n; ++i) {
    recent_[newest_][i] = Commanded{firings[i].pixel, mass_flow_per_w_ * firings[i].power_w * firings[i].duration_s};
  }
  recent_count_[newest_] = n;
}

double PropellantAccount::recent_kg(std::size_t pixel) const noexcept {
  double kg = 0.0;
  for (std::size_t c = 0; c < kLeadCycles; ++c) {
    for (std::size_t i = 0; i < recent_count_[c]; ++i) {
      if (recent_[c][i].pixel == pixel) kg += recent_[c][i].kg;
    }
  }
  return kg;
}

Reconciliation PropellantAccount::reconcile(std::size_t pixel, double booked_kg, double reported_kg) noexcept {
  Reconciliation r{};
  r.difference_kg = reported_kg - booked_kg;
  r.bound_kg = (kReportQuantumPct + config_.mismatch_pct) / 100.0 * pixel_mass_kg_ + recent_kg(pixel);
  r.mismatch = !(std::abs(r.difference_kg) <= r.bound_kg);  // NaN is a mismatch
  if (r.mismatch) {
    if (mismatches_ < std::numeric_limits<std::uint32_t>::max()) ++mismatches_;
    if (pixel < mismatched_.size() && !mismatched_.test(pixel)) {
      mismatched_.set(pixel);
      r.first_for_pixel = true;
    }
  }
  return r;
}

void PropellantAccount::average_drag(double drag_n, double dt_s) noexcept {
  if (!std::isfinite(drag_n) || drag_n < 0.0) return;
  if (!have_drag_) {
    have_drag_ = true;
    drag_average_n_ = drag_n;
    return;
  }
  if (!(dt_s > 0.0)) return;
  const double gain = 1.0 - std::exp(-dt_s / config_.drag_average_s);
  drag_average_n_ += gain * (drag_n - drag_average_n_);
}

PropellantSummary PropellantAccount::summary(const pixel_scheduler::PixelTable& table, const Eigen::Vector3d& v_hat_b,
                                             double orbit_period_s) const noexcept {
  PropellantSummary s{};
  s.budget = dups_propellant::budget(table);
  s.levelled_n_s = dups_propellant::levelled_impulse_n_s(s.budget);
  s.drag_average_n = drag_average_n_;
  const bool have_direction = v_hat_b.allFinite() && v_hat_b.norm() > 0.5;
  if (have_direction) {
    for (std::size_t k = 0; k < pixel_scheduler::kSides; ++k) {
      s.side_along_track_n_s[k] =
          std::max(0.0, dups_propellant::side_alignment(k, v_hat_b)) * s.budget.sides[k].impulse_n_s;
      s.along_track_n_s += s.side_along_track_n_s[k];
    }
    s.turn = dups_propellant::best_turn(s.budget, v_hat_b);
    s.aft_side = dups_propellant::aft_side(v_hat_b);
  }
  s.endurance_s = dups_propellant::endurance_s(s.levelled_n_s, have_drag_ ? drag_average_n_ : 0.0);
  s.endurance_orbits = orbit_period_s > 0.0 ? s.endurance_s / orbit_period_s : 0.0;
  s.exhausted = s.levelled_n_s < config_.exhausted_below_n_s;
  return s;
}

}  // namespace pixelrig::fsw
