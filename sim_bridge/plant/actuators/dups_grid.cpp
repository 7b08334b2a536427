// dups_grid: pixel firings at power P: thrust T_p P, flow mdot_f P, until spent.
#include "actuators/dups_grid.hpp"

#include <algorithm>

#include "pixel_scheduler_config.hpp"

namespace pixelrig::plant {

DupsGridConfig load_dups_grid_config(const ConfigNode& mission) {
  DupsGridConfig c;
  // The platform figures through the flight side's own loader: one reading of them.
  try {
    c.spacecraft = pixel_scheduler::load_spacecraft_config(mission.yaml());
  } catch (const pixel_scheduler::ConfigError& e) {
    throw ConfigError(e.what());
  }
  const ConfigNode own = mission.child("actuators").child("dups_grid");
  c.max_pixel_power_w = own.number("max_pixel_power_w", Range::positive(1310.0));
  c.max_simultaneous_pixels = static_cast<std::size_t>(own.whole("max_simultaneous_pixels", 1, 32));
  c.rotating_status_per_step =
      static_cast<std::size_t>(own.whole("rotating_status_per_step", 0, 32));
  return c;
}

DupsGrid::DupsGrid(const DupsGridConfig& config)
    : config_(config), table_(std::make_unique<pixel_scheduler::PixelTable>()) {
  const auto status = table_->build(config.spacecraft);
  if (status != pixel_scheduler::LayoutStatus::kOk) {
    throw ConfigError("spacecraft: the DuPS pixel layout cannot be built for side length " +
                      format_number(config.spacecraft.side_length_m) + " m");
  }
  active_.reserve(config.max_simultaneous_pixels);
}

DupsCommandResult DupsGrid::command(std::size_t pixel, double power_w, double duration_s,
                                    double now_s) {
  if (pixel >= table_->size()) return DupsCommandResult::unknown_pixel;
  if (power_w > config_.max_pixel_power_w) return DupsCommandResult::power_too_high;
  auto it = std::find_if(active_.begin(), active_.end(),
                         [&](const Firing& f) { return f.pixel == pixel; });
  if (power_w <= 0.0 || duration_s <= 0.0) {  // a stop
    if (it != active_.end()) active_.erase(it);
    return DupsCommandResult::accepted;
  }
  const Firing firing{static_cast<std::uint16_t>(pixel), power_w, now_s + duration_s};
  if (it != active_.end()) {
    *it = firing;
  } else if (active_.size() >= config_.max_simultaneous_pixels) {
    return DupsCommandResult::no_free_slot;
  } else {
    active_.push_back(firing);
  }
  return DupsCommandResult::accepted;
}

double DupsGrid::fire_time_s(const Firing& f, double t_s, double dt_s, double power_fraction) const {
  const pixel_scheduler::Pixel& px = table_->pixel(f.pixel);
  if (px.health == pixel_scheduler::PixelHealth::kFailed || !(px.fuel_kg > 0.0)) return 0.0;
  const double flow_kg_s = config_.spacecraft.mass_flow_per_power_kg_s_w * f.power_w * power_fraction;
  const double fire_s = std::min({dt_s, f.until_s - t_s, px.fuel_kg / flow_kg_s});
  return fire_s > 0.0 ? fire_s : 0.0;
}

double DupsGrid::demand_w(double t_s, double dt_s) const {
  double w = 0.0;
  for (const Firing& f : active_) w += f.power_w * fire_time_s(f, t_s, dt_s, 1.0) / dt_s;
  return w;
}

ActuatorOutput DupsGrid::step(double t_s, double dt_s, double power_fraction,
                              const Eigen::Vector3d& flight_direction_b) {
  ActuatorOutput out;
  fired_last_step_.clear();
  const auto& sc = config_.spacecraft;
  const double fraction = std::clamp(power_fraction, 0.0, 1.0);
  for (const Firing& f : active_) {
    if (!(fraction > 0.0)) break;
    const double fire_s = fire_time_s(f, t_s, dt_s, fraction);
    if (!(fire_s > 0.0)) continue;
    const double power_w = f.power_w * fraction;
    const double flow_kg_s = sc.mass_flow_per_power_kg_s_w * power_w;
    const double share = fire_s / dt_s;
    const Eigen::Vector3d direction = table_->thrust_direction_b(f.pixel);
    out.add_point_force(direction * (sc.thrust_to_power_n_w * power_w * share), table_->pixel(f.pixel).position_b_m);
    if (edge_pixel(f.pixel)) {
      edge_impulse_at_cosine_n_s_ +=
          sc.thrust_to_power_n_w * power_w * fire_s * std::max(0.0, direction.dot(flight_direction_b));
    }
    out.mass_flow_kg_s += flow_kg_s * share;
    out.firing = true;
    table_->consume_fuel_kg(f.pixel, flow_kg_s * fire_s);
    fired_last_step_.push_back(f.pixel);
  }
  // Firings that ended (time up or pixel spent) free their slot.
  const double t_end = t_s + dt_s;
  active_.erase(std::remove_if(active_.begin(), active_.end(),
                               [&](const Firing& f) {
                                 return f.until_s <= t_end + 1e-12 ||
                                        !(table_->pixel(f.pixel).fuel_kg > 0.0);
                               }),
                active_.end());
  return out;
}

void DupsGrid::fail_pixel(std::size_t pixel) {
  if (pixel < table_->size()) table_->set_health(pixel, pixel_scheduler::PixelHealth::kFailed);
}

DupsGrid::Health DupsGrid::health(std::size_t pixel) const {
  const pixel_scheduler::Pixel& px = table_->pixel(pixel);
  if (px.health == pixel_scheduler::PixelHealth::kFailed) return Health::failed;
  return px.fuel_kg > 0.0 ? Health::ok : Health::spent;
}

bool DupsGrid::firing(std::size_t pixel) const {
  return std::find(fired_last_step_.begin(), fired_last_step_.end(), pixel) !=
         fired_last_step_.end();
}

std::size_t DupsGrid::pixels_spent() const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < table_->size(); ++i) n += health(i) == Health::spent ? 1u : 0u;
  return n;
}

std::size_t DupsGrid::pixels_failed() const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < table_->size(); ++i) n += health(i) == Health::failed ? 1u : 0u;
  return n;
}

double DupsGrid::fuel_remaining_kg() const {
  double kg = 0.0;
  for (std::size_t i = 0; i < table_->size(); ++i) kg += table_->pixel(i).fuel_kg;
  return kg;
}

bool DupsGrid::edge_pixel(std::size_t pixel) const {
  return table_->line(table_->pixel(pixel).line).kind == pixel_scheduler::LineKind::kEdgeHalfSide;
}

double DupsGrid::edge_impulse_left_n_s() const {
  double kg = 0.0;
  for (std::size_t i = 0; i < table_->size(); ++i) {
    if (table_->usable(i) && edge_pixel(i)) kg += table_->pixel(i).fuel_kg;
  }
  const auto& sc = config_.spacecraft;
  return sc.thrust_to_power_n_w * kg / sc.mass_flow_per_power_kg_s_w;
}

double DupsGrid::full_burn_time_s(double power_w) const {
  return config_.spacecraft.pixel_mass_kg /
         (power_w * config_.spacecraft.mass_flow_per_power_kg_s_w);
}

}  // namespace pixelrig::plant
