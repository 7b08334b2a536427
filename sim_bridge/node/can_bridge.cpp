// can_bridge: plant readings -> frames, frames -> plant commands, bad frames counted.
#include "can_bridge.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include <linux/can/error.h>

#include "catalog_lookup.hpp"
#include "pixelrig_messages.hpp"

namespace pixelrig::sim_bridge {
namespace {

using socketcan::Frame;

double clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }
double percent_half(double fraction) { return clamp(std::round(fraction * 200.0) / 2.0, 0.0, 100.0); }

// The plant's sensor frames: the targets of the garbage fault.
constexpr std::array<std::uint32_t, 7> kSensorIds = {
    msgs::GyroRates::frame_id,  msgs::FaradayCup::frame_id,   msgs::Magnetometer::frame_id,
    msgs::SunSensor::frame_id,  msgs::SolarArray::frame_id,   msgs::GnssPosition::frame_id,
    msgs::GnssVelocity::frame_id};

}  // namespace

const char* describe(FrameOutcome outcome) {
  switch (outcome) {
    case FrameOutcome::applied: return "applied";
    case FrameOutcome::ack: return "ack";
    case FrameOutcome::wrong_length: return "wrong length";
    case FrameOutcome::unknown_id: return "unknown id";
    case FrameOutcome::out_of_range: return "out of range";
    case FrameOutcome::not_for_mission: return "not for this mission";
    case FrameOutcome::unexpected: return "unexpected";
  }
  return "?";
}

CanBridge::CanBridge(const plant::Plant& plant)
    : vat_status_clock_(plant.vat() ? plant.vat()->config().status_rate_hz : 1.0),
      hall_status_clock_(plant.hall() ? plant.hall()->config().status_rate_hz : 1.0),
      battery_status_clock_(plant.battery() ? plant.battery()->config().status_rate_hz : 1.0) {}

template <class Msg>
bool CanBridge::push(const Msg& msg, std::vector<Frame>& out) {
  Frame f;
  f.id = Msg::frame_id;
  f.length = Msg::length;
  if (!msg.pack(f.data.data())) {
    ++counters_.encode_failed;
    return false;
  }
  out.push_back(f);
  return true;
}

std::vector<Frame> CanBridge::step_frames(const plant::SensorReadings& r, const plant::Plant& plant) {
  std::vector<Frame> out;
  out.reserve(32);
  if (r.gyro) {
    msgs::GyroRates m;
    m.rate_x_rad_s = r.gyro->rate_rad_s.x();
    m.rate_y_rad_s = r.gyro->rate_rad_s.y();
    m.rate_z_rad_s = r.gyro->rate_rad_s.z();
    m.counter = r.gyro->sequence % 16u;
    push(m, out);
  }
  if (r.faraday_cup) {
    msgs::FaradayCup m;
    m.current_face1_na = clamp(r.faraday_cup->current_a[0] * 1e9, -8000.0, 8000.0);
    m.current_face2_na =
        r.faraday_cup->faces > 1 ? clamp(r.faraday_cup->current_a[1] * 1e9, -8000.0, 8000.0) : 0.0;
    m.counter = r.faraday_cup->sequence % 256u;
    m.faces = static_cast<double>(r.faraday_cup->faces);
    push(m, out);
  }
  if (r.magnetometer) {
    msgs::Magnetometer m;
    m.field_x_nt = clamp(r.magnetometer->field_body_t.x() * 1e9, -131000.0, 131000.0);
    m.field_y_nt = clamp(r.magnetometer->field_body_t.y() * 1e9, -131000.0, 131000.0);
    m.field_z_nt = clamp(r.magnetometer->field_body_t.z() * 1e9, -131000.0, 131000.0);
    m.counter = r.magnetometer->sequence % 16u;
    push(m, out);
  }
  if (r.sun_sensor) {
    msgs::SunSensor m;
    m.sun_x = clamp(r.sun_sensor->sun_body.x(), -1.0, 1.0);
    m.sun_y = clamp(r.sun_sensor->sun_body.y(), -1.0, 1.0);
    m.sun_z = clamp(r.sun_sensor->sun_body.z(), -1.0, 1.0);
    m.visible_fraction = clamp(r.sun_sensor->visible_fraction, 0.0, 1.0);
    m.valid = r.sun_sensor->valid ? 1.0 : 0.0;
    m.counter = r.sun_sensor->sequence % 16u;
    push(m, out);
  }
  if (r.solar_array) {
    msgs::SolarArray m;
    m.power_w = clamp(r.solar_array->power_w, 0.0, 1300.0);
    m.voltage_v = clamp(r.solar_array->voltage_v, 0.0, 60.0);
    m.current_a = clamp(r.solar_array->current_a, 0.0, 60.0);
    m.counter = r.solar_array->sequence % 256u;
    push(m, out);
  }
  if (r.gnss) {
    msgs::GnssPosition p;
    p.pos_x_ecef_m = clamp(r.gnss->position_ecef_m.x(), -8388600.0, 8388600.0);
    p.pos_y_ecef_m = clamp(r.gnss->position_ecef_m.y(), -8388600.0, 8388600.0);
    p.pos_z_ecef_m = clamp(r.gnss->position_ecef_m.z(), -8388600.0, 8388600.0);
    p.fix_valid = r.gnss->fix_valid ? 1.0 : 0.0;
    push(p, out);
    msgs::GnssVelocity v;
    v.vel_x_ecef_m_s = clamp(r.gnss->velocity_ecef_m_s.x(), -8388.6, 8388.6);
    v.vel_y_ecef_m_s = clamp(r.gnss->velocity_ecef_m_s.y(), -8388.6, 8388.6);
    v.vel_z_ecef_m_s = clamp(r.gnss->velocity_ecef_m_s.z(), -8388.6, 8388.6);
    v.fix_valid = r.gnss->fix_valid ? 1.0 : 0.0;
    push(v, out);
  }

  const double t = plant.time_s();
  if (const plant::VatGrid* vat = plant.vat(); vat && vat_status_clock_.due(t)) {
    for (std::size_t f = 0; f < vat->faces(); ++f) {
      msgs::VatStatus m;
      m.face = static_cast<double>(f);
      m.active_quadrant = vat->active_quadrant(f);
      m.fault = vat->fault(f) ? 1.0 : 0.0;
      m.q1_fuel_pct = percent_half(vat->quadrant_fuel_fraction(f, 0));
      m.q2_fuel_pct = percent_half(vat->quadrant_fuel_fraction(f, 1));
      m.q3_fuel_pct = percent_half(vat->quadrant_fuel_fraction(f, 2));
      m.q4_fuel_pct = percent_half(vat->quadrant_fuel_fraction(f, 3));
      m.pixels_spent = static_cast<double>(std::min<std::size_t>(vat->pixels_spent(f), 88));
      m.pulses = static_cast<double>(vat->pulses(f) % 65536u);
      push(m, out);
    }
  }
  if (const plant::DupsGrid* dups = plant.dups(); dups && dups->size() > 0) {
    std::vector<std::size_t> report(dups->fired_last_step().begin(), dups->fired_last_step().end());
    for (std::size_t i = 0; i < dups->config().rotating_status_per_step; ++i) {
      report.push_back(dups_rotating_ % dups->size());
      ++dups_rotating_;
    }
    const double spent = static_cast<double>(std::min<std::size_t>(dups->pixels_spent(), 4095));
    const double failed = static_cast<double>(std::min<std::size_t>(dups->pixels_failed(), 4095));
    for (const std::size_t p : report) {
      msgs::DupsStatus m;
      m.pixel = static_cast<double>(p);
      m.fuel_pct = clamp(std::round(1000.0 * dups->pixel_fuel_kg(p) /
                                    dups->config().spacecraft.pixel_mass_kg) / 10.0, 0.0, 100.0);
      m.health = static_cast<double>(dups->health(p));
      m.firing = dups->firing(p) ? 1.0 : 0.0;
      m.pixels_spent = spent;
      m.pixels_failed = failed;
      m.counter = dups_counter_++ % 256u;
      push(m, out);
    }
  }
  if (const plant::HallThruster* hall = plant.hall(); hall && hall_status_clock_.due(t)) {
    msgs::HallStatus m;
    m.firing = hall->firing() ? 1.0 : 0.0;
    m.fault = static_cast<double>(hall->fault());
    m.discharge_power_w = hall->firing() ? clamp(std::round(hall->commanded_power_w()), 0.0, 150.0) : 0.0;
    m.anode_propellant_g = clamp(std::round(hall->anode_propellant_kg() * 1e4) / 10.0, 0.0, 6553.5);
    m.cathode_xenon_g = clamp(std::round(hall->cathode_propellant_kg() * 1e5) / 100.0, 0.0, 655.35);
    m.counter = hall_counter_++ % 256u;
    push(m, out);
  }
  if (const plant::Battery* battery = plant.battery(); battery && battery_status_clock_.due(t)) {
    msgs::BatteryStatus m;
    m.state_of_charge_pct = clamp(std::round(battery->state_of_charge() * 1000.0) / 10.0, 0.0, 100.0);
    m.power_w = clamp(std::round(battery->power_w() * 20.0) / 20.0, -1600.0, 1600.0);
    m.voltage_v = clamp(std::round(battery->config().bus_voltage_v * 1000.0) / 1000.0, 0.0, 60.0);
    m.counter = battery_counter_++ % 256u;
    push(m, out);
  }
  return out;
}

Frame CanBridge::step_tick(std::uint32_t step, double sim_time_s) {
  msgs::StepTick m;
  m.step = step;
  m.sim_time_s = clamp(std::round(sim_time_s * 1000.0) / 1000.0, 0.0, 4294967.295);
  std::vector<Frame> out;
  push(m, out);
  return out.empty() ? Frame{} : out.front();
}

std::vector<Frame> CanBridge::garbage(std::size_t n, plant::RandomStream& stream) {
  std::vector<Frame> out;
  for (std::size_t i = 0; i < n; ++i) {
    Frame f;
    for (auto& b : f.data) b = static_cast<std::uint8_t>(stream.engine()() & 0xFFu);
    switch (stream.index(3)) {
      case 0: {  // an identifier the DBC does not define, in the sensor band
        std::uint32_t id = 0x100;
        for (int tries = 0; tries < 64; ++tries) {
          id = 0x100u + static_cast<std::uint32_t>(stream.index(0x80));
          if (msgs::find_message(id) == nullptr) break;
        }
        f.id = id;
        f.length = 8;
        break;
      }
      case 1: {  // a defined sensor frame of the wrong length
        f.id = kSensorIds[stream.index(kSensorIds.size())];
        f.length = static_cast<std::uint8_t>(stream.index(8));  // 0..7, never the defined 8
        break;
      }
      default: {  // a defined sensor frame with random contents (often out of range)
        f.id = kSensorIds[stream.index(kSensorIds.size())];
        f.length = msgs::find_message(f.id)->length;
        break;
      }
    }
    out.push_back(f);
  }
  counters_.garbage_sent += n;
  return out;
}

std::vector<Frame> CanBridge::error_frames(const plant::BusErrorBurst& burst) {
  Frame f;
  f.error = true;
  f.length = CAN_ERR_DLC;
  switch (burst.error) {
    case plant::BusError::protocol:
      f.id = CAN_ERR_PROT;
      f.data[2] = CAN_ERR_PROT_BIT;
      break;
    case plant::BusError::controller:
      f.id = CAN_ERR_CRTL;
      f.data[1] = CAN_ERR_CRTL_RX_PASSIVE;
      break;
    case plant::BusError::bus_off:
      f.id = CAN_ERR_BUSOFF;
      break;
  }
  counters_.error_frames_sent += burst.frames;
  return std::vector<Frame>(burst.frames, f);
}

Frame CanBridge::tick_fault(plant::TickFault fault, std::uint32_t step, double time_s, double previous_time_s) {
  if (fault == plant::TickFault::duplicate || step == 0) {
    ++counters_.ticks_duplicated;
    return step_tick(step, time_s);
  }
  ++counters_.ticks_stale;
  return step_tick(step - 1, previous_time_s);
}

FrameOutcome CanBridge::reject(FrameOutcome outcome, const Frame& frame, const char* what) {
  char text[200];
  std::snprintf(text, sizeof text, "frame 0x%03x [%u bytes]: %s", static_cast<unsigned>(frame.id),
                static_cast<unsigned>(frame.length), what);
  last_rejection_ = text;
  switch (outcome) {
    case FrameOutcome::wrong_length: ++counters_.wrong_length; break;
    case FrameOutcome::unknown_id: ++counters_.unknown_id; break;
    case FrameOutcome::out_of_range: ++counters_.out_of_range; break;
    case FrameOutcome::not_for_mission: ++counters_.not_for_mission; break;
    case FrameOutcome::unexpected: ++counters_.unexpected; break;
    default: break;
  }
  return outcome;
}

FrameOutcome CanBridge::handle(const Frame& frame, plant::Plant& plant, StepAck* ack) {
  ++counters_.received;
  if (frame.extended || frame.remote) {
    return reject(FrameOutcome::unknown_id, frame, "extended or remote frame");
  }
  const msgs::MessageInfo* info = msgs::find_message(frame.id);
  if (info == nullptr) return reject(FrameOutcome::unknown_id, frame, "unknown frame id");

  // Decodes into m, or rejects with the codec's own description of the fault.
  auto decode = [&](auto& m) -> std::optional<FrameOutcome> {
    const msgs::CodecResult r = m.unpack(frame.data.data(), frame.length);
    if (r) return std::nullopt;
    char text[160];
    msgs::describe(info, frame.id, frame.length, r, text, sizeof text);
    return reject(r.status == msgs::CodecStatus::wrong_length ? FrameOutcome::wrong_length
                                                              : FrameOutcome::out_of_range,
                  frame, text);
  };
  const double now = plant.time_s();

  switch (frame.id) {
    case msgs::StepAck::frame_id: {
      msgs::StepAck m;
      if (auto bad = decode(m)) return *bad;
      ++counters_.acks;
      if (ack) {
        ack->step = static_cast<std::uint32_t>(m.step);
        ack->participant = static_cast<std::uint8_t>(m.participant);
        ack->overrun = m.overrun > 0.5;
        ack->cycle_time_us = static_cast<std::uint32_t>(m.cycle_time_us);
      }
      return FrameOutcome::ack;
    }
    case msgs::VatCommand::frame_id: {
      msgs::VatCommand m;
      if (auto bad = decode(m)) return *bad;
      if (!plant.vat()) return reject(FrameOutcome::not_for_mission, frame, "VatCommand: no vacuum-arc grid");
      plant.vat()->command({static_cast<std::uint8_t>(m.quadrant_face1),
                            static_cast<std::uint8_t>(m.quadrant_face2)},
                           m.fire_duration_s, now);
      ++counters_.applied;
      return FrameOutcome::applied;
    }
    case msgs::DupsFireCommand::frame_id: {
      msgs::DupsFireCommand m;
      if (auto bad = decode(m)) return *bad;
      if (!plant.dups()) return reject(FrameOutcome::not_for_mission, frame, "DupsFireCommand: no DuPS");
      const auto pixel = static_cast<std::size_t>(m.pixel);
      switch (plant.command_dups(pixel, m.power_w, m.duration_s)) {
        case plant::DupsCommandResult::accepted:
          ++counters_.applied;
          return FrameOutcome::applied;
        case plant::DupsCommandResult::unknown_pixel:
          return reject(FrameOutcome::out_of_range, frame, "DupsFireCommand: no such pixel");
        case plant::DupsCommandResult::power_too_high:
          return reject(FrameOutcome::out_of_range, frame, "DupsFireCommand: power above the pixel's limit");
        case plant::DupsCommandResult::no_free_slot:
          return reject(FrameOutcome::out_of_range, frame, "DupsFireCommand: no free firing slot");
      }
      return FrameOutcome::applied;
    }
    case msgs::HallCommand::frame_id: {
      msgs::HallCommand m;
      if (auto bad = decode(m)) return *bad;
      if (!plant.hall()) return reject(FrameOutcome::not_for_mission, frame, "HallCommand: no Hall thruster");
      plant.hall()->command(m.enable > 0.5, m.power_w, m.burn_duration_s, now);
      ++counters_.applied;
      return FrameOutcome::applied;
    }
    case msgs::MagnetorquerCommand::frame_id: {
      msgs::MagnetorquerCommand m;
      if (auto bad = decode(m)) return *bad;
      if (!plant.magnetorquer()) {
        return reject(FrameOutcome::not_for_mission, frame, "MagnetorquerCommand: no magnetorquers");
      }
      plant.magnetorquer()->command(Eigen::Vector3d(m.dipole_x_am2, m.dipole_y_am2, m.dipole_z_am2));
      ++counters_.applied;
      return FrameOutcome::applied;
    }
    default:
      return reject(FrameOutcome::unexpected, frame, info->name);
  }
}

}  // namespace pixelrig::sim_bridge
