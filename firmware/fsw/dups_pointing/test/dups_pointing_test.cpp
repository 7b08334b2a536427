// dups_pointing unit tests (HexSat's own configuration): the attitude is determined from
// sun and field consistent with the epoch and the GNSS position (to 0.5 deg); pointing modes
// are refused before that; in nadir pointing DupsFireCommand frames go out only when armed
// and fire-enabled, within the hardware's slots and the pixel power limit; no power (eclipse),
// no firing and a shortfall event; in eclipse the battery's share above its reserve, while
// BatteryStatus is fresh; the drag estimate is Sentman's plate drag in the
// Harris-Priester bounds, the impulse owed in eclipse is counted and repaid (capped); a pixel reported failed is never fired again; ground
// tracking switches to the AGT reference near a target on the ground track; no heap.
#include "dups_pointing.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <set>

#include "controller_rig.hpp"
#include "free_molecular_drag.hpp"
#include "frames/quaternion.hpp"
#include "heap_guard.hpp"

namespace fsw = pixelrig::fsw;
namespace msgs = pixelrig::msgs;
namespace nav = pixelrig::fsw::navigation;

namespace {
constexpr double kRe = 6378137.0, kDeg = nav::kPi / 180.0;

struct Rig : fsw::testing::ControllerRig {
  //! target_latitude_deg: one ground target at that latitude, longitude 0 (else the config's);
  //! catch_up_time_s: fsw.drag.catch_up_time_s (else the config's); edit: any other change
  //! to the configuration before the controller is made (it is a mode listener from then on).
  explicit Rig(double target_latitude_deg = NAN, double catch_up_time_s = NAN,
               const std::function<void(fsw::DupsPointingConfig&)>& edit = nullptr)
      : ControllerRig("hexsat") {
    if (std::isfinite(target_latitude_deg)) {
      config.dups->targets[0] = {target_latitude_deg * kDeg, 0.0};
      config.dups->target_count = 1;
    }
    if (std::isfinite(catch_up_time_s)) config.dups->drag.catch_up_time_s = catch_up_time_s;
    if (edit) edit(*config.dups);
    dups = std::make_unique<fsw::DupsPointingController>(*config.dups, bus, modes, parameters, events, output);
    modes.add_listener(*dups);
    // A polar orbit at 250 km, over the equator at longitude 0 at t = 0, heading north.
    r_e = Eigen::Vector3d(kRe + 250e3, 0, 0);
    const double v = std::sqrt(3.986004418e14 / r_e.norm());
    v_e = Eigen::Vector3d(0, -nav::kEarthRotationRadS * r_e.x(), v);
    const Eigen::Matrix3d c_ei = nav::ecef_from_eci(config.dups->epoch_days_utc, config.dups->tt_minus_utc_s);
    const Eigen::Vector3d r_i = c_ei.transpose() * r_e;
    const Eigen::Vector3d v_i = c_ei.transpose() * (v_e + Eigen::Vector3d(0, 0, nav::kEarthRotationRadS).cross(r_e));
    q_true = pixelrig::hexsat_attitude::nadir_reference(pixelrig::frames::lvlh_from_state(r_i, v_i)).q_ib;
    const double days = config.dups->epoch_days_utc;
    sun_i = nav::sun_direction_eci(days + config.dups->tt_minus_utc_s / 86400.0);
    field_i = c_ei.transpose() * nav::field_ecef_t(config.dups->field, r_e, nav::decimal_year(days));
  }
  std::unique_ptr<fsw::DupsPointingController> dups;
  Eigen::Vector3d r_e, v_e, sun_i, field_i;
  Eigen::Quaterniond q_true;
  long step = 0;
  double power_w = 150.0;
  double battery_pct = NAN;  //!< BatteryStatus at 1 Hz while finite

  std::vector<msgs::DupsFireCommand> cycle(bool sun_visible = true) {
    const double t = 0.1 * static_cast<double>(step);
    gyro(Eigen::Vector3d::Zero());
    magnetometer(q_true.conjugate() * field_i);
    sun(q_true.conjugate() * sun_i, sun_visible ? 1.0 : 0.0, sun_visible);
    array(sun_visible ? power_w : 0.0);
    if (step % 10 == 0 && std::isfinite(battery_pct)) battery(battery_pct, -20.0);
    if (step % 10 == 0) gnss(r_e, v_e);  // the same fix: a short test, the orbit barely moves
    ++step;
    dups->run(begin(t));
    return sent<msgs::DupsFireCommand>();
  }
};
}  // namespace

TEST(DupsPointing, DeterminesTheAttitudeAndGatesThePointingModes) {
  Rig r;
  for (int k = 0; k < 15; ++k) r.cycle();  // boot -> detumble; attitude acquired
  ASSERT_TRUE(r.dups->orbit_valid());
  ASSERT_TRUE(r.dups->attitude_valid());
  EXPECT_LT(pixelrig::frames::rotation_angle(r.dups->attitude_q_ib().conjugate() * r.q_true), 0.5 * kDeg);
  EXPECT_TRUE(r.saw_event(fsw::EventId::kAttitudeAcquired));
  // Without the sun sensor for long, the attitude is still propagated (gyro) and stays valid.
  EXPECT_EQ(r.modes.request(fsw::Mode::kNadirPointing, fsw::ModeReason::kTelecommand), fsw::Refusal::kNone);
  Rig fresh;
  fresh.cycle(false);
  EXPECT_FALSE(fresh.dups->attitude_valid());
  EXPECT_EQ(fresh.modes.request(fsw::Mode::kNadirPointing, fsw::ModeReason::kTelecommand), fsw::Refusal::kVetoed);
}

TEST(DupsPointing, FiresOnlyArmedWithinSlotsAndPower) {
  Rig r;
  for (int k = 0; k < 15; ++k) r.cycle();
  ASSERT_EQ(r.modes.request(fsw::Mode::kNadirPointing, fsw::ModeReason::kTelecommand), fsw::Refusal::kNone);
  EXPECT_TRUE(r.cycle().empty());  // disarmed
  r.modes.arm();
  EXPECT_TRUE(r.cycle().empty());  // not fire-enabled
  r.modes.fire_enable();
  const auto f = r.cycle();
  ASSERT_FALSE(f.empty());  // drag compensation at least
  EXPECT_LE(f.size(), r.config.dups->scheduler.max_simultaneous_pixels);
  double total_w = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_EQ(f[i].slot, static_cast<double>(i));
    EXPECT_LE(f[i].power_w, r.config.dups->scheduler.pixel_power_max_w + 0.02);
    EXPECT_NEAR(f[i].duration_s, 0.1, 1e-3);
    total_w += f[i].power_w;
  }
  EXPECT_LE(total_w, 150.0 * 0.8 + 0.1);  // dups_power_fraction of the array's power
  EXPECT_GT(r.dups->force_demand_n().norm(), 0.0);
  EXPECT_TRUE(r.dups->propulsion().thruster_on);
  // Eclipse: no power, no firing, a shortfall.
  r.saw_event(fsw::EventId::kScheduleShortfall);
  EXPECT_TRUE(r.cycle(false).empty());
  EXPECT_TRUE(r.saw_event(fsw::EventId::kScheduleShortfall));
}

TEST(DupsPointing, DragEstimateAndTheImpulseOwedInEclipse) {
  Rig r(NAN, 1.0);  // repay the owed impulse over 1 s: the demand cap shows at once
  for (int k = 0; k < 15; ++k) r.cycle();
  ASSERT_EQ(r.modes.request(fsw::Mode::kNadirPointing, fsw::ModeReason::kTelecommand), fsw::Refusal::kNone);
  r.modes.arm();
  r.modes.fire_enable();
  r.cycle();
  // Nadir: a flat side into the flow, the facesheets edge-on. Sentman's C_D A for the
  // configured temperature and composition; density within Harris-Priester's night and day
  // values at 250 km (Table 3.8: 5.709e-11, 9.308e-11 kg/m^3).
  const fsw::OnboardDragConfig& dc = r.config.dups->drag;
  const double v = r.v_e.norm();  // ECEF velocity = velocity relative to the co-rotating air
  const auto flow = pixelrig::free_molecular_drag::flow_parameters(v, dc.temperature_k, dc.mean_molecular_mass_kg,
                                                                  dc.wall_temperature_k, dc.accommodation);
  const double s = r.config.dups->scheduler.spacecraft.side_length_m, t = r.config.dups->scheduler.spacecraft.thickness_m;
  const double shear = 2.0 * 1.5 * std::sqrt(3.0) * s * s / (flow.speed_ratio * std::sqrt(nav::kPi));
  const double cd_a =
      pixelrig::free_molecular_drag::hexagonal_plate_drag_n(Eigen::Vector3d(1, 0, 0), 1.0, flow, s, t).norm() / 0.5;
  EXPECT_GT(cd_a, shear);  // the facesheets' shear is in it
  const double d = r.dups->drag_estimate_n();
  EXPECT_GT(d, 0.5 * 5.709e-11 * v * v * cd_a * 0.99);
  EXPECT_LT(d, 0.5 * 9.308e-11 * v * v * cd_a * 1.01);
  EXPECT_LT(r.dups->owed_impulse_n_s(), 0.1 * d);  // delivered in sunlight
  // Eclipse, 10 s: nothing delivered, D x 10 s owed.
  for (int k = 0; k < 100; ++k) r.cycle(false);
  EXPECT_NEAR(r.dups->owed_impulse_n_s(), 10.0 * d, 0.05 * d);
  // Sunlight again: D + owed / 1 s, capped at max_demand_ratio D, and the debt shrinks.
  r.cycle();
  EXPECT_NEAR(r.dups->force_demand_n().norm(), dc.max_demand_ratio * r.dups->drag_estimate_n(), 1e-9);
  const double owed = r.dups->owed_impulse_n_s();
  for (int k = 0; k < 10; ++k) r.cycle();
  EXPECT_LT(r.dups->owed_impulse_n_s(), owed);
  // Firing off: nothing is owed.
  r.modes.disarm(0);
  r.cycle(false);
  EXPECT_EQ(r.dups->owed_impulse_n_s(), 0.0);
}

// In eclipse the DuPS lives on the battery's share (fsw.power: 90 W above a 30 % reserve):
// never more, nothing at or below the reserve, nothing once BatteryStatus goes stale.
TEST(DupsPointing, InEclipseTheBatteryShareAboveItsReserve) {
  Rig r;
  r.battery_pct = 80.0;
  for (int k = 0; k < 15; ++k) r.cycle();
  ASSERT_EQ(r.modes.request(fsw::Mode::kNadirPointing, fsw::ModeReason::kTelecommand), fsw::Refusal::kNone);
  r.modes.arm();
  r.modes.fire_enable();
  const double share = r.config.dups->power.battery_share_w;
  ASSERT_EQ(share, 90.0);
  auto power_of = [](const std::vector<msgs::DupsFireCommand>& fs) {
    double w = 0.0;
    for (const auto& f : fs) w += f.power_w;
    return w;
  };
  double fired_w = 0.0;
  for (int k = 0; k < 30; ++k) {
    const double w = power_of(r.cycle(false));
    EXPECT_LE(w, share + 0.05 * 8) << "cycle " << k;  // DupsFireCommand's 0.02 W steps
    fired_w = std::max(fired_w, w);
  }
  EXPECT_GT(fired_w, 0.0);  // the drag is compensated in eclipse
  EXPECT_NEAR(r.dups->power_available_w(), share, 1e-12);
  EXPECT_LT(r.dups->owed_impulse_n_s(), 0.2 * r.dups->drag_estimate_n());  // nothing much owed
  // At the reserve: nothing for the DuPS.
  r.battery_pct = 30.0;
  for (int k = 0; k < 10; ++k) r.cycle(false);
  for (int k = 0; k < 20; ++k) EXPECT_EQ(power_of(r.cycle(false)), 0.0);
  EXPECT_EQ(r.dups->power_available_w(), 0.0);
  // Above it again, then silent: after inputs.max_age_s.battery (3.5 s) nothing either.
  r.battery_pct = 60.0;
  for (int k = 0; k < 10; ++k) r.cycle(false);
  EXPECT_NEAR(r.dups->power_available_w(), share, 1e-12);
  r.battery_pct = NAN;
  for (int k = 0; k < 40; ++k) r.cycle(false);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(power_of(r.cycle(false)), 0.0);
  EXPECT_EQ(r.dups->power_available_w(), 0.0);
}

TEST(DupsPointing, FailedPixelIsNeverFiredAgain) {
  Rig r;
  for (int k = 0; k < 15; ++k) r.cycle();
  r.modes.request(fsw::Mode::kNadirPointing, fsw::ModeReason::kTelecommand);
  r.modes.arm();
  r.modes.fire_enable();
  std::set<int> fired;
  for (int k = 0; k < 5; ++k) {
    for (const auto& f : r.cycle()) fired.insert(static_cast<int>(f.pixel));
  }
  ASSERT_FALSE(fired.empty());
  for (int p : fired) {
    msgs::DupsStatus s;
    s.pixel = p;
    s.fuel_pct = 90;
    s.health = 2;
    s.counter = 1;
    r.pending.push_back(pixelrig::fsw::testing::frame_of(s));
  }
  std::set<int> after;
  for (int k = 0; k < 20; ++k) {
    for (const auto& f : r.cycle()) after.insert(static_cast<int>(f.pixel));
  }
  for (int p : fired) EXPECT_EQ(after.count(p), 0u) << "pixel " << p;
  EXPECT_TRUE(r.saw_event(fsw::EventId::kPixelFailed));
}

TEST(DupsPointing, AReportOffTheBookIsAMismatchOncePerPixelAndTheReportWins) {
  Rig r;
  for (int k = 0; k < 15; ++k) r.cycle();
  r.modes.request(fsw::Mode::kNadirPointing, fsw::ModeReason::kTelecommand);
  r.modes.arm();
  r.modes.fire_enable();
  std::set<int> fired;
  for (int k = 0; k < 5; ++k) {
    for (const auto& f : r.cycle()) fired.insert(static_cast<int>(f.pixel));
  }
  ASSERT_FALSE(fired.empty());
  const auto report = [&](int pixel, double fuel_pct) {
    msgs::DupsStatus s;
    s.pixel = pixel;
    s.fuel_pct = fuel_pct;
    s.health = 0;
    s.counter = static_cast<double>(r.step % 256);
    r.pending.push_back(pixelrig::fsw::testing::frame_of(s));
  };
  const double pixel_kg = r.config.dups->scheduler.spacecraft.pixel_mass_kg;
  const int quiet = *fired.begin();
  // A pixel never fired, reported as the book has it (full, to the report's 0.1 %): agreed.
  int never = 0;
  while (fired.count(never)) ++never;
  report(never, 100.0);
  // A fired pixel reported as the book has it, rounded to the report's quantum: agreed.
  report(quiet, std::round(1000.0 * r.dups->scheduler().table().pixel(quiet).fuel_kg / pixel_kg) / 10.0);
  r.saw_event(fsw::EventId::kPropellantMismatch);
  r.cycle();
  EXPECT_FALSE(r.saw_event(fsw::EventId::kPropellantMismatch));
  EXPECT_EQ(r.modes.faults() & static_cast<std::uint8_t>(fsw::Fault::kPropellant), 0);
  EXPECT_EQ(r.dups->account().mismatches(), 0u);
  // The plant says a pixel fsw never fired is half spent: a mismatch, the fault bit, and
  // the report is taken.
  report(never, 50.0);
  r.cycle();
  EXPECT_TRUE(r.saw_event(fsw::EventId::kPropellantMismatch));
  EXPECT_NE(r.modes.faults() & static_cast<std::uint8_t>(fsw::Fault::kPropellant), 0);
  EXPECT_NEAR(r.dups->scheduler().table().pixel(never).fuel_kg, 0.5 * pixel_kg, 1e-15);
  EXPECT_EQ(r.dups->account().mismatches(), 1u);
  // The same pixel off the book again: counted, but no second event.
  report(never, 10.0);
  r.cycle();
  EXPECT_FALSE(r.saw_event(fsw::EventId::kPropellantMismatch));
  EXPECT_EQ(r.dups->account().mismatches(), 2u);
  // The summary sees the report: the side of that pixel holds less than a full side.
  const fsw::PropellantSummary sum = r.dups->propellant_summary();
  const std::size_t side = r.dups->scheduler().table().pixel(never).line / 2;
  EXPECT_LT(sum.budget.sides[side].impulse_n_s, sum.budget.sides[(side + 3) % 6].impulse_n_s + 1e-12);
  EXPECT_GT(sum.drag_average_n, 0.0);
  EXPECT_GT(sum.endurance_s, 0.0);
}

namespace {
//! Reports every edge pixel of the sides `which` selects empty, 50 reports a cycle.
template <typename Which>
std::size_t empty_edge_pixels(Rig& r, Which which) {
  const auto& table = r.dups->scheduler().table();
  std::size_t emptied = 0;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const std::size_t line = table.pixel(i).line;
    if (line >= pixelrig::pixel_scheduler::kEdgeLines || !which(line / 2)) continue;
    msgs::DupsStatus st;
    st.pixel = static_cast<double>(i);
    st.fuel_pct = 0.0;
    st.health = 0;
    st.counter = 1;
    r.pending.push_back(pixelrig::fsw::testing::frame_of(st));
    if (++emptied % 50 == 0) r.cycle();  // within BusInput's 64 DupsStatus reports a cycle
  }
  r.cycle();
  return emptied;
}
}  // namespace

// Wear levelling: with the aft side and its two neighbours reported empty, the three full
// sides face forward; the next check (fsw.wear_levelling.check_interval_s) turns the plate
// by 180 deg (3 steps), flown as a yaw of the reference; disabled, it never turns.
TEST(DupsPointing, WearLevellingTurnsTheFullestSideAft) {
  struct Flight {
    bool turned = false, event = false;
    std::uint32_t turns = 0;
    double error_end_rad = 0.0, yaw_torque_end_nm = 0.0;
  };
  // Both flights last the same number of cycles, so that they compare at the same instant.
  const auto fly = [](bool enabled) {
    Flight out;
    Rig r(NAN, NAN, [enabled](fsw::DupsPointingConfig& c) { c.wear_levelling.enabled = enabled; });
    for (int k = 0; k < 15; ++k) r.cycle();
    EXPECT_EQ(r.modes.request(fsw::Mode::kNadirPointing, fsw::ModeReason::kTelecommand), fsw::Refusal::kNone);
    r.modes.arm();
    r.modes.fire_enable();
    for (int k = 0; k < 10; ++k) r.cycle();
    EXPECT_FALSE(r.saw_event(fsw::EventId::kWearLevelTurn)) << "a full plate turned";
    const std::size_t aft = r.dups->propellant_summary().aft_side;
    const std::size_t emptied = empty_edge_pixels(
        r, [aft](std::size_t side) { return side == aft || side == (aft + 1) % 6 || side == (aft + 5) % 6; });
    EXPECT_GT(emptied, 150u);  // three sides of 60 edge pixels (s = 0.55 m)
    const fsw::PropellantSummary before = r.dups->propellant_summary();
    EXPECT_EQ(before.turn.steps, 3);
    EXPECT_LT(before.along_track_n_s, 0.01);
    for (int k = 0; k < 700; ++k) {
      r.cycle();
      out.turned |= r.dups->wear_levelling().turning();
      out.event |= r.saw_event(fsw::EventId::kWearLevelTurn);
    }
    for (int k = 0; k < 1000; ++k) r.cycle();
    out.turns = r.dups->wear_levelling().turns();
    out.error_end_rad = r.dups->attitude_error_rad();
    out.yaw_torque_end_nm = r.dups->torque_demand_nm().z();
    return out;
  };
  const Flight on = fly(true), off = fly(false);
  EXPECT_TRUE(on.turned && on.event);
  EXPECT_EQ(on.turns, 1u);
  EXPECT_FALSE(off.turned || off.event);
  EXPECT_EQ(off.turns, 0u);
  // The turn is flown on top of the reference: 100 s or more into it (the check comes within
  // 60 s; 0.001 deg/s^2 from rest) the reference has turned 5 to 9 deg about z from the
  // attitude the rig holds still. (Without levelling the error is the Earth's rotation of the
  // fix the rig repeats, ~0.7 deg in 170 s: that rigs the margin.)
  EXPECT_GT(on.error_end_rad - off.error_end_rad, 4.0 * kDeg);
  EXPECT_LT(on.error_end_rad - off.error_end_rad, 10.0 * kDeg);
  EXPECT_GT(std::abs(on.yaw_torque_end_nm), 10.0 * std::abs(off.yaw_torque_end_nm));
}

// Exhaustion: every edge pixel spent, so no side can push along track however the plate
// turns: within a second the event, the fault bit and drag_comp_exhausted, where nothing
// is demanded along track and nothing owed, and the facesheets still hold the attitude.
TEST(DupsPointing, ExhaustedAlongTrackAuthorityIsAModeWithoutDragDemand) {
  Rig r;
  for (int k = 0; k < 15; ++k) r.cycle();
  ASSERT_EQ(r.modes.request(fsw::Mode::kNadirPointing, fsw::ModeReason::kTelecommand), fsw::Refusal::kNone);
  r.modes.arm();
  r.modes.fire_enable();
  for (int k = 0; k < 20; ++k) r.cycle();
  EXPECT_FALSE(r.saw_event(fsw::EventId::kDragCompExhausted));
  // Five sides empty: the sixth still gives along-track impulse once turned aft.
  empty_edge_pixels(r, [](std::size_t side) { return side != 4; });
  for (int k = 0; k < 20; ++k) r.cycle();
  EXPECT_EQ(r.modes.mode(), fsw::Mode::kNadirPointing);
  EXPECT_FALSE(r.saw_event(fsw::EventId::kDragCompExhausted));
  EXPECT_GT(r.dups->force_demand_n().norm(), 0.0);
  empty_edge_pixels(r, [](std::size_t side) { return side == 4; });
  bool event = false;
  for (int k = 0; k < 11 && r.modes.mode() != fsw::Mode::kDragCompExhausted; ++k) {
    r.cycle();
    event |= r.saw_event(fsw::EventId::kDragCompExhausted);
  }
  EXPECT_TRUE(event);
  ASSERT_EQ(r.modes.mode(), fsw::Mode::kDragCompExhausted);
  EXPECT_NE(r.modes.faults() & static_cast<std::uint8_t>(fsw::Fault::kPropellant), 0);
  EXPECT_TRUE(r.dups->propellant_summary().exhausted);
  std::set<int> lines;
  for (int k = 0; k < 20; ++k) {
    for (const auto& f : r.cycle(false)) lines.insert(r.dups->scheduler().table().pixel(static_cast<std::size_t>(f.pixel)).line);
  }
  EXPECT_EQ(r.dups->force_demand_n().norm(), 0.0);
  EXPECT_EQ(r.dups->owed_impulse_n_s(), 0.0) << "nothing owed in eclipse: nothing is demanded";
  for (int line : lines) EXPECT_GE(line, static_cast<int>(pixelrig::pixel_scheduler::kEdgeLines));
  // The mode can be left and entered by telecommand like the other pointing modes.
  EXPECT_EQ(r.modes.request(fsw::Mode::kSafe, fsw::ModeReason::kTelecommand), fsw::Refusal::kNone);
  EXPECT_EQ(r.modes.request(fsw::Mode::kDragCompExhausted, fsw::ModeReason::kTelecommand), fsw::Refusal::kNone);
}

// Yaw on two adjacent sides: with drag compensation off (the parameter at 0) the demand is a
// pure torque, and a yaw error of 3 deg asks for one about z. Sides 3 and 4 alone push only
// inside their 60 deg wedge: exactly, no edge pixel can make it, and yaw would drift. With
// pixel_scheduler.in_plane_force_slack_n the edge pixels hold it, the force accepted is
// summed in yaw_hold_impulse_n_s (HkPower).
TEST(DupsPointing, YawIsHeldOnTwoAdjacentSidesWithinTheForceSlack) {
  struct Flight {
    bool edge_fired = false;
    double yaw_hold_n_s = 0.0;
  };
  const auto fly = [](double slack_n) {
    Flight out;
    Rig r(NAN, NAN, [slack_n](fsw::DupsPointingConfig& c) {
      c.wear_levelling.enabled = false;
      c.scheduler.in_plane_force_slack_n = slack_n;
    });
    r.set("drag_compensation_scale", 0.0);
    for (int k = 0; k < 15; ++k) r.cycle();
    EXPECT_EQ(r.modes.request(fsw::Mode::kNadirPointing, fsw::ModeReason::kTelecommand), fsw::Refusal::kNone);
    r.modes.arm();
    r.modes.fire_enable();
    empty_edge_pixels(r, [](std::size_t side) { return side != 3 && side != 4; });
    r.q_true = r.q_true * Eigen::Quaterniond(Eigen::AngleAxisd(3.0 * kDeg, Eigen::Vector3d::UnitZ()));
    for (int k = 0; k < 30; ++k) r.cycle();  // the estimate follows the new attitude
    for (int k = 0; k < 20; ++k) {
      for (const auto& f : r.cycle()) {
        out.edge_fired |= r.dups->scheduler().table().pixel(static_cast<std::size_t>(f.pixel)).line <
                          pixelrig::pixel_scheduler::kEdgeLines;
      }
    }
    EXPECT_GT(std::abs(r.dups->torque_demand_nm().z()), 0.0);
    out.yaw_hold_n_s = r.dups->yaw_hold_impulse_n_s();
    return out;
  };
  const Flight exact = fly(0.0), held = fly(1e-4);
  EXPECT_FALSE(exact.edge_fired);
  EXPECT_EQ(exact.yaw_hold_n_s, 0.0);
  EXPECT_TRUE(held.edge_fired);
  EXPECT_GT(held.yaw_hold_n_s, 0.0);
  EXPECT_LE(held.yaw_hold_n_s, 1e-4 * 0.1 * 65);  // at most the slack, every cycle since the sides emptied
}

TEST(DupsPointing, TheOwedImpulseIsCapped) {
  Rig r(NAN, NAN, [](fsw::DupsPointingConfig& c) { c.drag.max_owed_n_s = 0.001; });
  for (int k = 0; k < 15; ++k) r.cycle();
  ASSERT_EQ(r.modes.request(fsw::Mode::kNadirPointing, fsw::ModeReason::kTelecommand), fsw::Refusal::kNone);
  r.modes.arm();
  r.modes.fire_enable();
  for (int k = 0; k < 100; ++k) r.cycle(false);  // 10 s unpowered: D x 10 s would be owed
  ASSERT_GT(10.0 * r.dups->drag_estimate_n(), 0.002);
  EXPECT_DOUBLE_EQ(r.dups->owed_impulse_n_s(), 0.001);
}

TEST(DupsPointing, GroundTrackingUsesTheAgtReferenceNearATarget) {
  // A target 1 deg ahead on the ground track (north of the sub-satellite point at lon 0).
  Rig r(1.0);
  for (int k = 0; k < 15; ++k) r.cycle();
  ASSERT_EQ(r.modes.request(fsw::Mode::kGroundTracking, fsw::ModeReason::kTelecommand), fsw::Refusal::kNone);
  r.cycle();
  EXPECT_TRUE(r.dups->tracking_target());
  // Nadir pointing ignores targets; a target far away is not tracked either.
  r.modes.request(fsw::Mode::kNadirPointing, fsw::ModeReason::kTelecommand);
  r.cycle();
  EXPECT_FALSE(r.dups->tracking_target());
  Rig far(40.0);
  for (int k = 0; k < 15; ++k) far.cycle();
  far.modes.request(fsw::Mode::kGroundTracking, fsw::ModeReason::kTelecommand);
  far.cycle();
  EXPECT_EQ(far.modes.mode(), fsw::Mode::kGroundTracking);
  EXPECT_FALSE(far.dups->tracking_target());
}

TEST(DupsPointing, NoHeapPerCycle) {
  Rig r;
  for (int k = 0; k < 15; ++k) r.cycle();
  r.modes.request(fsw::Mode::kNadirPointing, fsw::ModeReason::kTelecommand);
  r.modes.arm();
  r.modes.fire_enable();
  r.cycle();
  r.pending.reserve(64);
  pixelrig::testing::HeapGuard guard;
  for (int k = 0; k < 50; ++k) {
    const double t = 0.1 * static_cast<double>(r.step++);
    r.gyro(Eigen::Vector3d::Zero());
    r.magnetometer(r.q_true.conjugate() * r.field_i);
    r.sun(r.q_true.conjugate() * r.sun_i, 1.0, true);
    r.array(150.0);
    r.dups->run(r.begin(t));
  }
  EXPECT_EQ(guard.allocations(), 0u);
}
