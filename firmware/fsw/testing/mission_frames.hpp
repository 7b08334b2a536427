// The frames a mission's plant sends each 0.1 s step, at the DBC's nominal rates, for the
// in-process tests (app_test) and the in-process benchmark (bench/fsw): gyro, magnetometer,
// sun sensor (10 Hz), GNSS position and velocity (1 Hz), and per mission the Faraday cup
// and the thruster's status frames (Cube-de-ALPS), the solar array and the DuPS status
// frames (HexSat: the fired pixels plus one rotating), the solar array and the Hall
// thruster's status (POGSat); then the StepTick. Signed telecommands as the ground builds
// them. Header-only, heap use is the caller's (a std::vector per step).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "auth.hpp"
#include "frame_port.hpp"
#include "pixelrig_messages.hpp"

namespace pixelrig::fsw::testing {

template <class Message>
Frame make_frame(const Message& m) {
  Frame f;
  pack_frame(m, f);
  return f;
}

//! The development key of config/fsw/development.key.
inline auth::Key development_key() {
  return auth::parse_key_text("8f3a5c7e91b2d4f60a1c3e5b7d9f1a2c4e6b8d0f2a4c6e8b1d3f5a7c9e0b2d4f", "dev");
}

inline std::array<Frame, 3> signed_telecommand(std::uint32_t sequence, std::uint8_t opcode, double value,
                                               std::uint16_t argument_id = 0,
                                               const auth::Key& key = development_key()) {
  msgs::TcHeader h;
  h.sequence = sequence;
  h.opcode = opcode;
  h.argument_id = argument_id;
  h.key_id = 0;
  msgs::TcArgument a;
  a.sequence_low = sequence & 0xFFFF;
  a.value = value;
  const Frame hf = make_frame(h), af = make_frame(a);
  auth::HmacSha256 hmac;
  hmac.set_key(key.data(), key.size());
  const auth::Mac mac = auth::telecommand_mac(hmac, hf.data.data(), af.data.data());
  Frame mf;
  mf.id = msgs::TcAuth::frame_id;
  mf.length = 8;
  for (std::size_t i = 0; i < 8; ++i) mf.data[i] = mac[i];
  return {hf, af, mf};
}

struct StepInputs {
  Eigen::Vector3d omega_b_rad_s = Eigen::Vector3d(0.01, -0.02, 0.005);
  double cup_na = 20.0;          //!< Cube-de-ALPS: SN = 20 at epsilon 1 nA
  double sun_fraction = 1.0;
  double array_power_w = 150.0;
  double altitude_m = 500e3;
  std::size_t dups_status_frames = 9;  //!< HexSat: 8 fired + 1 rotating
  double dups_fuel_pct = 99.0;         //!< HexSat: the fuel every DupsStatus reports
};

//! The plant's frames of step k (t = 0.1 k), then its StepTick.
inline std::vector<Frame> plant_step(const std::string& mission, std::uint32_t k, const StepInputs& in) {
  std::vector<Frame> out;
  out.reserve(32);
  const double t = 0.1 * k;
  msgs::GyroRates g;
  g.rate_x_rad_s = in.omega_b_rad_s.x();
  g.rate_y_rad_s = in.omega_b_rad_s.y();
  g.rate_z_rad_s = in.omega_b_rad_s.z();
  g.counter = k % 16;
  out.push_back(make_frame(g));
  msgs::Magnetometer b;
  b.field_x_nt = 30000.0 * std::cos(0.01 * t);
  b.field_y_nt = 30000.0 * std::sin(0.01 * t);
  b.field_z_nt = 12000.0;
  b.counter = k % 16;
  out.push_back(make_frame(b));
  msgs::SunSensor s;
  s.sun_x = 0.8;
  s.sun_y = 0.6;
  s.sun_z = 0.0;
  s.visible_fraction = in.sun_fraction;
  s.valid = in.sun_fraction > 0.01 ? 1 : 0;
  s.counter = k % 16;
  out.push_back(make_frame(s));
  if (k % 10 == 0) {
    const double r = 6378137.0 + in.altitude_m;
    msgs::GnssPosition p;
    p.pos_x_ecef_m = r * std::cos(0.001 * t);
    p.pos_y_ecef_m = 0.0;
    p.pos_z_ecef_m = r * std::sin(0.001 * t);
    p.fix_valid = 1;
    msgs::GnssVelocity v;
    v.vel_x_ecef_m_s = -7600.0 * std::sin(0.001 * t);
    v.vel_y_ecef_m_s = -470.0;
    v.vel_z_ecef_m_s = 7600.0 * std::cos(0.001 * t);
    v.fix_valid = 1;
    out.push_back(make_frame(p));
    out.push_back(make_frame(v));
  }
  if (mission == "cubedealps") {
    msgs::FaradayCup c;
    c.current_face1_na = in.cup_na;
    c.current_face2_na = 0.0;
    c.counter = k % 256;
    c.faces = 1;
    out.push_back(make_frame(c));
    msgs::VatStatus vs;
    vs.face = 0;
    vs.active_quadrant = 4;
    vs.q1_fuel_pct = vs.q2_fuel_pct = vs.q3_fuel_pct = vs.q4_fuel_pct = 99.5;
    vs.pulses = k % 65536;
    out.push_back(make_frame(vs));
  } else {
    msgs::SolarArray a;
    a.power_w = in.array_power_w;
    a.voltage_v = 28.0;
    a.current_a = in.array_power_w / 28.0;
    a.counter = k % 256;
    out.push_back(make_frame(a));
  }
  if (mission == "hexsat") {
    for (std::size_t i = 0; i < in.dups_status_frames; ++i) {
      msgs::DupsStatus d;
      d.pixel = static_cast<double>((k * 7 + i * 13) % 500);
      d.fuel_pct = in.dups_fuel_pct;
      d.health = 0;
      d.counter = static_cast<double>((k * in.dups_status_frames + i) % 256);
      out.push_back(make_frame(d));
    }
  }
  if (mission == "pogsat") {
    msgs::HallStatus h;
    h.anode_propellant_g = 1000.0;
    h.cathode_xenon_g = 200.0;
    h.counter = k % 256;
    out.push_back(make_frame(h));
  }
  msgs::StepTick tick;
  tick.step = k;
  tick.sim_time_s = t;
  out.push_back(make_frame(tick));
  return out;
}

}  // namespace pixelrig::fsw::testing
