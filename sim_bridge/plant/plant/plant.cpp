// plant: the composition of dynamics, environment, sensors, actuators and faults.
#include "plant/plant.hpp"

#include <cmath>

#include "earth/earth.hpp"
#include "plant/random_stream.hpp"

namespace pixelrig::plant {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

ConfigNode load_mission(const Scenario& s) { return ConfigNode::load_file(s.mission_file); }

//! ECEF from ECI and Earth's rate, from the propagator's own Earth model (earth/), so the
//! GNSS receiver turns the same Earth as the air and the geomagnetic field.
EarthRotationModel earth_rotation_for(const PlantConfig& c) {
  const earth::Epoch epoch = c.orbit.epoch;
  const double rate_rad_s = c.environment.earth.rotation_rate_rad_s;
  return [epoch, rate_rad_s](const TruthState& truth, const EnvironmentSample&) {
    const earth::Orientation o =
        earth::orientation(epoch.days_utc_at(truth.time_s), epoch.tt_minus_utc_s);
    EarthRotation r;
    r.ecef_from_eci = o.eci_to_ecef;
    r.omega_eci_rad_s = o.pole_eci * rate_rad_s;
    return r;
  };
}

SensorSuiteConfig sensor_config_for(const Scenario& s) {
  try {
    return load_sensor_config(load_mission(s));
  } catch (const ConfigError& e) {
    throw ConfigError(s.mission_file + ": " + e.what());
  }
}

}  // namespace

PlantConfig plant_config_for(const Scenario& s, const std::string& data_dir) {
  return with_scenario(load_plant_config_file(s.mission_file, data_dir), s);
}

PlantConfig with_scenario(PlantConfig c, const Scenario& s) {
  const std::string where = s.file.empty() ? std::string("scenario") : s.file;
  if (s.epoch_utc) {
    const auto days = earth::parse_utc(*s.epoch_utc);
    if (!days) {
      throw ConfigError(where + ": epoch_utc: must be YYYY-MM-DDThh:mm:ssZ (1901..2099), got '" +
                        *s.epoch_utc + "'");
    }
    c.orbit.epoch.days_utc = *days;
  }
  if (s.initial_orbit) {
    const ScenarioOrbit& o = *s.initial_orbit;
    auto& k = c.orbit.initial;
    k.semi_major_axis_m = c.environment.earth.equatorial_radius_m + o.altitude_km * 1e3;
    k.eccentricity = o.eccentricity;
    if (k.semi_major_axis_m * (1.0 - k.eccentricity) < c.environment.earth.equatorial_radius_m + 100e3) {
      throw ConfigError(where + ": initial_orbit.eccentricity: puts the perigee below 100 km");
    }
    k.inclination_rad = o.inclination_deg * kDeg;
    k.raan_rad = o.raan_deg * kDeg;
    k.argument_of_perigee_rad = o.argument_of_perigee_deg * kDeg;
    k.true_anomaly_rad = o.true_anomaly_deg * kDeg;
  }
  if (s.initial_attitude) {
    c.attitude.q_ib = s.initial_attitude->q_ib;
    c.attitude.omega_body_rad_s = s.initial_attitude->omega_body_rad_s;
  }
  c.integrator.step_s = s.step_s;
  return c;
}

Plant::Plant(const Scenario& scenario, const std::string& data_dir)
    : Plant(scenario, plant_config_for(scenario, data_dir)) {}

Plant::Plant(const Scenario& scenario, const PlantConfig& dynamics)
    : scenario_(scenario),
      propagator_(with_scenario(dynamics, scenario)),
      sensors_(sensor_config_for(scenario), scenario.seed, earth_rotation_for(propagator_.config())) {
  sensors_.set_magnetometer_enabled(!scenario.cage_in_loop);
  const ConfigNode mission = load_mission(scenario);
  try {
    if (mission.has_value("actuators")) {
      const ConfigNode a = mission.child("actuators");
      if (a.has_value("vat_grid")) {
        vat_ = std::make_unique<VatGrid>(load_vat_grid_config(mission),
                                         RandomStream(scenario.seed, "vat_grid"));
      }
      if (a.has_value("dups_grid")) dups_ = std::make_unique<DupsGrid>(load_dups_grid_config(mission));
      if (a.has_value("hall_thruster")) {
        hall_ = std::make_unique<HallThruster>(load_hall_thruster_config(mission));
      }
      if (a.has_value("magnetorquer")) {
        magnetorquer_ = std::make_unique<Magnetorquer>(load_magnetorquer_config(mission));
      }
    }
    if (mission.has_value("power") && mission.child("power").has_value("battery")) {
      if (!sensors_.has(SensorId::solar_array)) {
        throw ConfigError("power.battery: needs sensors.solar_array (the array that charges it)");
      }
      battery_ = std::make_unique<Battery>(load_battery_config(mission));
    }
    if (vat_ && mission.has_value("faraday_cup")) {
      cone_sn_firing_ = mission.child("faraday_cup").number("sn_firing", Range::closed(0.5, 100.0));
    }
  } catch (const ConfigError& e) {
    throw ConfigError(scenario.mission_file + ": " + e.what());
  }

  // Faults: check their targets exist in this mission; draw the random pixels now, from
  // their own stream, so that the choice is part of the seeded run.
  RandomStream fault_stream(scenario.seed, "faults");
  loss_stream_ = RandomStream(scenario.seed, "frame_loss");
  const std::string where = scenario.file.empty() ? std::string("scenario") : scenario.file;
  for (std::size_t i = 0; i < scenario.faults.size(); ++i) {
    FaultSpec f = scenario.faults[i];
    const std::string field = where + ": faults[" + std::to_string(i) + "]";
    switch (f.type) {
      case FaultType::sensor_stuck:
      case FaultType::sensor_dropout:
      case FaultType::noise_burst:
      case FaultType::frame_loss:
        if (!sensors_.has(*sensor_from_name(f.target))) {
          throw ConfigError(field + ".target: mission " + scenario.mission + " has no " + f.target);
        }
        break;
      case FaultType::pixel_failure:
        if (f.target == "vat_grid") {
          if (!vat_) throw ConfigError(field + ".target: mission " + scenario.mission + " has no vat_grid");
          if (f.face >= vat_->faces()) throw ConfigError(field + ".face: the layout has " + std::to_string(vat_->faces()) + " face(s)");
          if (!f.pixel) f.pixel = fault_stream.index(vat_->pixels_per_face());
          if (*f.pixel >= vat_->pixels_per_face()) throw ConfigError(field + ".pixel: a face has " + std::to_string(vat_->pixels_per_face()) + " pixels");
        } else {
          if (!dups_) throw ConfigError(field + ".target: mission " + scenario.mission + " has no dups_grid");
          if (!f.pixel) f.pixel = fault_stream.index(dups_->size());
          if (*f.pixel >= dups_->size()) throw ConfigError(field + ".pixel: the grid has " + std::to_string(dups_->size()) + " pixels");
        }
        break;
      case FaultType::thruster_failure:
        if (!hall_) throw ConfigError(field + ".target: mission " + scenario.mission + " has no hall_thruster");
        break;
      case FaultType::bus_garbage:
      case FaultType::error_frames:
      case FaultType::step_tick:
        break;
    }
    faults_.push_back(f);
  }
  fault_applied_.assign(faults_.size(), false);
}

bool Plant::finished() const { return !finish_reason().empty(); }

std::string Plant::finish_reason() const {
  if (step_ >= scenario_.step_count()) return "duration";
  if (scenario_.stop_altitude_km && environment().altitude_m < *scenario_.stop_altitude_km * 1e3) {
    return "stop altitude";
  }
  return "";
}

SensorReadings Plant::sample_sensors() {
  const double t = time_s();
  SensorFaultSet faults{};
  for (const FaultSpec& f : faults_) {
    if (!f.active_at(t, time_slack_s())) continue;
    const auto id = sensor_from_name(f.target);
    if (!id) continue;
    SensorFaults& s = faults[index(*id)];
    switch (f.type) {
      case FaultType::sensor_stuck: s.stuck = true; break;
      case FaultType::sensor_dropout: s.dropout = true; break;
      case FaultType::noise_burst: s.noise_scale *= f.noise_scale; break;
      case FaultType::frame_loss: s.loss_probability = std::max(s.loss_probability, f.probability); break;
      default: break;
    }
  }
  // One draw per lossy sensor and step, in sensor order: the same seed loses the same frames.
  for (SensorFaults& s : faults) {
    if (s.loss_probability > 0.0) s.loss_draw = loss_stream_.uniform();
  }
  return sensors_.sample(truth(), environment(), faults);
}

PlantRecord Plant::record() const {
  PlantRecord r;
  const TruthState& s = truth();
  const EnvironmentSample& e = environment();
  r.step = step_;
  r.time_s = s.time_s;
  r.truth = s;
  r.altitude_m = e.altitude_m;
  r.shadow_fraction = e.shadow_fraction;
  r.sun_direction_body = s.q_ib.conjugate() * e.sun_direction_eci;
  r.field_eci_t = e.field_eci_t;
  r.field_body_t = s.q_ib.conjugate() * e.field_eci_t;
  r.solar_array_power_w = sensors_.solar_array_power_w(s, e);
  if (vat_) r.propellant_remaining_kg = vat_->fuel_remaining_kg();
  if (dups_) r.propellant_remaining_kg = dups_->fuel_remaining_kg();
  if (hall_) r.propellant_remaining_kg = hall_->anode_propellant_kg();
  if (battery_) {
    r.battery_energy_j = battery_->energy_j();
    r.battery_state_of_charge = battery_->state_of_charge();
    r.battery_power_w = battery_->power_w();
  }
  r.thrust_body_n = last_output_.force_body_n;
  r.actuator_torque_body_n_m = last_output_.torque_body_n_m;
  r.thruster_firing = last_output_.firing;
  const Eigen::Vector3d dipole =
      magnetorquer_ ? magnetorquer_->dipole_body_am2() : Eigen::Vector3d::Zero();
  const Loads l = propagator_.loads(last_output_, dipole);
  r.torque_body_n_m = l.aerodynamic_torque_body_n_m + l.srp_torque_body_n_m +
                      l.gravity_gradient_torque_body_n_m + l.magnetic_torque_body_n_m +
                      l.actuator_torque_body_n_m;
  return r;
}

DupsCommandResult Plant::command_dups(std::size_t pixel, double power_w, double duration_s) {
  if (!dups_) return DupsCommandResult::unknown_pixel;
  const DupsCommandResult r = dups_->command(pixel, power_w, duration_s, time_s());
  switch (r) {
    case DupsCommandResult::unknown_pixel: ++counters_.dups_rejected_unknown_pixel; break;
    case DupsCommandResult::power_too_high: ++counters_.dups_rejected_power; break;
    case DupsCommandResult::no_free_slot: ++counters_.dups_rejected_no_slot; break;
    case DupsCommandResult::accepted: break;
  }
  return r;
}

void Plant::apply_actuator_faults() {
  const double t = time_s();
  bool hall_failed = false;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    if (f.type == FaultType::pixel_failure && !fault_applied_[i] && t + time_slack_s() >= f.start_s) {
      if (f.target == "vat_grid" && vat_) vat_->fail_pixel(f.face, *f.pixel);
      if (f.target == "dups_grid" && dups_) dups_->fail_pixel(*f.pixel);
      fault_applied_[i] = true;
      ++counters_.pixel_failures_injected;
    }
    if (f.type == FaultType::thruster_failure && f.active_at(t, time_slack_s())) hall_failed = true;
  }
  if (hall_) hall_->set_failed(hall_failed);
}

void Plant::advance() {
  const double t = time_s();
  const double dt = step_s();
  apply_actuator_faults();
  ActuatorOutput out;
  if (vat_) out += vat_->step(t, dt);
  // The bus: what the array gives at t_k and the battery can add, shared by the firings.
  const double array_w = battery_ ? sensors_.solar_array_power_w(truth(), environment()) : 0.0;
  double dups_load_w = 0.0;
  if (dups_) {
    double fraction = 1.0;
    if (battery_) {
      const double demand_w = dups_->demand_w(t, dt);
      const double available_w = battery_->available_w(array_w, dt);
      if (demand_w > available_w) {
        fraction = available_w / demand_w;
        totals_.dups_power_limited_s += dt;
      }
      dups_load_w = demand_w * fraction;
    }
    const Eigen::Vector3d v = truth().velocity_eci_m_s;
    const Eigen::Vector3d flight_b =
        v.norm() > 0.0 ? Eigen::Vector3d(truth().q_ib.conjugate() * v.normalized()) : Eigen::Vector3d::Zero();
    out += dups_->step(t, dt, fraction, flight_b);
  }
  if (battery_) {
    battery_->step(array_w, dups_load_w, dt);
    totals_.power_unmet_j = battery_->unmet_j();
  }
  if (hall_) out += hall_->step(t, dt, environment().shadow_fraction);
  const Eigen::Vector3d dipole =
      magnetorquer_ ? magnetorquer_->dipole_body_am2() : Eigen::Vector3d::Zero();
  add_to_totals(out, dt);
  const Eigen::Vector3d omega_before = truth().omega_body_rad_s;
  propagator_.step(out, dipole, dt);
  totals_.abs_omega_change_rad_s += (truth().omega_body_rad_s - omega_before).norm();
  last_output_ = out;
  ++step_;
}

void Plant::add_to_totals(const ActuatorOutput& out, double dt_s) {
  const TruthState& x = truth();
  const EnvironmentSample& e = environment();
  const Eigen::Vector3d dipole =
      magnetorquer_ ? magnetorquer_->dipole_body_am2() : Eigen::Vector3d::Zero();
  totals_.drag_impulse_n_s += propagator_.loads(out, dipole).drag_force_eci_n.norm() * dt_s;
  totals_.propellant_used_kg += out.mass_flow_kg_s * dt_s;
  if (!out.firing) return;
  const Eigen::Vector3d force_eci = x.q_ib * out.force_body_n;
  totals_.firing_time_s += dt_s;
  totals_.impulse_n_s += force_eci.norm() * dt_s;
  if (x.velocity_eci_m_s.norm() > 0.0) {
    totals_.impulse_along_track_n_s += force_eci.dot(x.velocity_eci_m_s.normalized()) * dt_s;
  }
  if (e.shadow_fraction < 1.0) totals_.firing_not_full_sun_s += dt_s;
  if (vat_ && cone_sn_firing_ > 0.0) {
    bool outside = false;
    bool far_outside = false;
    for (std::size_t f = 0; f < vat_->faces(); ++f) {
      if (vat_->last_step_pulses(f) == 0) continue;
      const std::optional<double> sn = sensors_.faraday_cup_true_sn(x, e, f);
      if (!sn) continue;
      outside = outside || *sn < cone_sn_firing_;
      far_outside = far_outside || *sn < 1.0;
    }
    if (outside) totals_.firing_outside_cone_s += dt_s;
    if (far_outside) totals_.firing_far_outside_cone_s += dt_s;
  }
}

std::size_t Plant::bus_garbage_frames() const {
  std::size_t n = 0;
  for (const FaultSpec& f : faults_) {
    if (f.type == FaultType::bus_garbage && f.active_at(time_s(), time_slack_s())) n += f.frames_per_step;
  }
  return n;
}

std::vector<BusErrorBurst> Plant::bus_error_frames() const {
  std::vector<BusErrorBurst> out;
  for (const FaultSpec& f : faults_) {
    if (f.type == FaultType::error_frames && f.active_at(time_s(), time_slack_s())) {
      out.push_back({f.bus_error, f.frames_per_step});
    }
  }
  return out;
}

std::optional<TickFault> Plant::tick_fault() const {
  for (const FaultSpec& f : faults_) {
    if (f.type == FaultType::step_tick && f.active_at(time_s(), time_slack_s())) return f.tick;
  }
  return std::nullopt;
}

}  // namespace pixelrig::plant
