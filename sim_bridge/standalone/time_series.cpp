// time_series: CSV rows of the plant's truth, sensors and actuators.
#include "time_series.hpp"

#include <cmath>
#include <stdexcept>

namespace pixelrig::standalone {
namespace {

void vec3(std::vector<std::string>& c, const std::string& stem, const std::string& unit) {
  for (const char* axis : {"x", "y", "z"}) c.push_back(stem + "_" + axis + (unit.empty() ? "" : "_" + unit));
}

}  // namespace

TimeSeriesWriter::TimeSeriesWriter(const std::string& path, const plant::Plant& plant,
                                   const std::vector<std::string>& extra)
    : file_(std::fopen(path.c_str(), "wb")), path_(path) {
  if (file_ == nullptr) throw std::runtime_error(path + ": cannot be written");
  cup_ = plant.sensors().has(plant::SensorId::faraday_cup);
  gyro_ = plant.sensors().has(plant::SensorId::gyro);
  vat_ = plant.vat() != nullptr;
  dups_ = plant.dups() != nullptr;
  hall_ = plant.hall() != nullptr;
  magnetorquer_ = plant.magnetorquer() != nullptr;
  battery_ = plant.battery() != nullptr;

  std::vector<std::string> c = {"time_s", "step"};
  vec3(c, "position_eci", "m");
  vec3(c, "velocity_eci", "m_s");
  for (const char* q : {"q_ib_w", "q_ib_x", "q_ib_y", "q_ib_z"}) c.push_back(q);
  vec3(c, "omega_body", "rad_s");
  c.insert(c.end(), {"altitude_m", "shadow_fraction"});
  vec3(c, "sun_direction_body", "");
  vec3(c, "field_body", "t");
  c.insert(c.end(), {"solar_array_power_w", "propellant_remaining_kg", "mass_kg"});
  vec3(c, "thrust_body", "n");
  vec3(c, "torque_body", "n_m");
  c.push_back("thruster_firing");
  // The run's totals so far (plant::RunTotals): what the campaign criteria check.
  c.insert(c.end(), {"firing_time_s", "impulse_n_s", "impulse_along_track_n_s", "propellant_used_kg",
                     "drag_impulse_n_s", "abs_omega_change_rad_s", "firing_outside_cone_s",
                     "firing_far_outside_cone_s", "firing_not_full_sun_s"});
  if (gyro_) vec3(c, "gyro_rate", "rad_s");
  if (cup_) c.insert(c.end(), {"cup_current_face1_a", "cup_current_face2_a"});
  if (vat_) {
    c.insert(c.end(), {"vat_active_quadrant_face1", "vat_active_quadrant_face2", "vat_pulses",
                       "vat_pixels_spent"});
  }
  if (dups_) {
    c.insert(c.end(), {"dups_pixels_fired", "dups_pixels_spent", "dups_edge_impulse_left_n_s",
                       "dups_edge_impulse_at_cosine_n_s"});
  }
  if (hall_) c.insert(c.end(), {"hall_firing", "hall_cathode_xenon_kg", "hall_firing_outside_full_sun_s"});
  if (magnetorquer_) vec3(c, "magnetorquer_dipole", "a_m2");
  if (battery_) {
    c.insert(c.end(), {"battery_energy_j", "battery_state_of_charge", "battery_power_w", "dups_power_limited_s",
                       "power_unmet_j"});
  }
  c.insert(c.end(), extra.begin(), extra.end());

  const plant::Scenario& s = plant.scenario();
  std::fprintf(file_, "# pixelrig plant_run: scenario %s (%s), mission %s, seed %llu, step %.10g s\n",
               s.name.c_str(), s.file.c_str(), s.mission.c_str(),
               static_cast<unsigned long long>(s.seed), s.step_s);
  std::fprintf(file_, "# columns carry their units in their names: _s, _m, _m_s, _rad_s, _t, _w, "
                      "_kg, _n, _n_m, _a, _a_m2, _j; others are dimensionless; empty = not sampled\n");
  for (std::size_t i = 0; i < c.size(); ++i) std::fprintf(file_, "%s%s", i ? "," : "", c[i].c_str());
  std::fprintf(file_, "\n");
}

void keep_latest(plant::SensorReadings& latest, const plant::SensorReadings& r) {
  if (r.faraday_cup) latest.faraday_cup = r.faraday_cup;
  if (r.gyro) latest.gyro = r.gyro;
  if (r.sun_sensor) latest.sun_sensor = r.sun_sensor;
  if (r.solar_array) latest.solar_array = r.solar_array;
  if (r.gnss) latest.gnss = r.gnss;
  if (r.magnetometer) latest.magnetometer = r.magnetometer;
}

TimeSeriesWriter::~TimeSeriesWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void TimeSeriesWriter::number(double v) {
  char buf[32];
  // %.17g round-trips every double; integers come out as integers.
  std::snprintf(buf, sizeof buf, "%.17g", v);
  if (!line_.empty()) line_ += ',';
  line_ += buf;
}

void TimeSeriesWriter::empty() { line_ += ','; }

void TimeSeriesWriter::end_row() {
  line_ += '\n';
  std::fwrite(line_.data(), 1, line_.size(), file_);
  line_.clear();
  ++rows_;
}

void TimeSeriesWriter::write(const plant::Plant& plant, const plant::SensorReadings& latest,
                             const std::vector<double>& extra) {
  const plant::PlantRecord r = plant.record();
  auto v3 = [&](const Eigen::Vector3d& v) {
    for (Eigen::Index i = 0; i < 3; ++i) number(v[i]);
  };
  number(r.time_s);
  number(static_cast<double>(r.step));
  v3(r.truth.position_eci_m);
  v3(r.truth.velocity_eci_m_s);
  number(r.truth.q_ib.w());
  number(r.truth.q_ib.x());
  number(r.truth.q_ib.y());
  number(r.truth.q_ib.z());
  v3(r.truth.omega_body_rad_s);
  number(r.altitude_m);
  number(r.shadow_fraction);
  v3(r.sun_direction_body);
  v3(r.field_body_t);
  number(r.solar_array_power_w);
  number(r.propellant_remaining_kg);
  number(r.truth.mass_kg);
  v3(r.thrust_body_n);
  v3(r.torque_body_n_m);
  number(r.thruster_firing ? 1.0 : 0.0);
  const plant::RunTotals& t = plant.totals();
  for (const double x : {t.firing_time_s, t.impulse_n_s, t.impulse_along_track_n_s, t.propellant_used_kg,
                         t.drag_impulse_n_s, t.abs_omega_change_rad_s, t.firing_outside_cone_s,
                         t.firing_far_outside_cone_s, t.firing_not_full_sun_s}) {
    number(x);
  }
  if (gyro_) {
    if (latest.gyro) {
      v3(latest.gyro->rate_rad_s);
    } else {
      empty(); empty(); empty();
    }
  }
  if (cup_) {
    if (latest.faraday_cup) {
      number(latest.faraday_cup->current_a[0]);
      if (latest.faraday_cup->faces > 1) number(latest.faraday_cup->current_a[1]); else empty();
    } else {
      empty(); empty();
    }
  }
  if (vat_) {
    const plant::VatGrid& v = *plant.vat();
    number(v.active_quadrant(0));
    if (v.faces() > 1) number(v.active_quadrant(1)); else empty();
    number(static_cast<double>(v.pulses(0) + (v.faces() > 1 ? v.pulses(1) : 0)));
    number(static_cast<double>(v.pixels_spent(0) + (v.faces() > 1 ? v.pixels_spent(1) : 0)));
  }
  if (dups_) {
    number(static_cast<double>(plant.dups()->fired_last_step().size()));
    number(static_cast<double>(plant.dups()->pixels_spent()));
    number(plant.dups()->edge_impulse_left_n_s());
    number(plant.dups()->edge_impulse_at_cosine_n_s());
  }
  if (hall_) {
    number(plant.hall()->firing() ? 1.0 : 0.0);
    number(plant.hall()->cathode_propellant_kg());
    number(plant.hall()->firing_outside_full_sun_s());
  }
  if (magnetorquer_) v3(plant.magnetorquer()->dipole_body_am2());
  if (battery_) {
    number(r.battery_energy_j);
    number(r.battery_state_of_charge);
    number(r.battery_power_w);
    number(t.dups_power_limited_s);
    number(t.power_unmet_j);
  }
  for (const double x : extra) number(x);
  end_row();
}

}  // namespace pixelrig::standalone
