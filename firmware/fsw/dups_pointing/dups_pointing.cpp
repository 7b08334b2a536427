// dups_pointing: navigation -> reference -> controller + drag -> scheduler -> DupsFireCommand.
#include "dups_pointing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "free_molecular_drag.hpp"
#include "harris_priester.hpp"
#include "mutants.hpp"
#include "pixelrig_messages.hpp"

namespace pixelrig::fsw {
namespace {
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
}

DupsPointingController::DupsPointingController(const DupsPointingConfig& config, const BusInput& input,
                                               ModeManager& modes, const ParameterStore& parameters,
                                               EventQueue& events, Executive::OutputFrames& output)
    : config_(config),
      input_(input),
      modes_(modes),
      parameters_(parameters),
      events_(events),
      output_(output),
      p_power_fraction_(parameters.bind("dups_power_fraction")),
      p_drag_scale_(parameters.bind("drag_compensation_scale")),
      p_filter_gain_(parameters.bind("attitude_filter_gain")),
      orbit_(config.attitude.orbit.earth_mu_m3_s2),
      attitude_(config.estimator),
      rate_filter_(config.attitude.rate_filter_time_constant_s) {
  if (scheduler_.init(config_.scheduler) != pixel_scheduler::InitStatus::kOk) {
    throw std::runtime_error("dups_pointing: the pixel scheduler refuses the HexSat configuration");
  }
  if (controller_.init(config_.attitude.spacecraft, config_.attitude.controller) !=
      hexsat_attitude::ControllerStatus::kOk) {
    throw std::runtime_error("dups_pointing: the attitude controller refuses its configuration");
  }
  if (!account_.init(config_.propellant, config_.scheduler.spacecraft.pixel_mass_kg,
                     config_.scheduler.spacecraft.mass_flow_per_power_kg_s_w)) {
    throw std::runtime_error("dups_pointing: the propellant account refuses its configuration");
  }
  if (!wear_.init(config_.wear_levelling)) {
    throw std::runtime_error("dups_pointing: wear levelling refuses its configuration");
  }
  fuel_full_kg_ = static_cast<double>(scheduler_.table().size()) * config_.scheduler.spacecraft.pixel_mass_kg;
}

bool DupsPointingController::may_enter(Mode to, ModeReason) noexcept {
  if (to != Mode::kNadirPointing && to != Mode::kGroundTracking && to != Mode::kDragCompExhausted) return true;
  return attitude_.valid() && orbit_.valid();
}

DupsPointingController::CycleTime DupsPointingController::cycle_time(const CycleContext& ctx) const noexcept {
  CycleTime c;
  c.days_utc = config_.epoch_days_utc + ctx.time_s / navigation::kSecondsPerDay;
  c.c_ei = navigation::ecef_from_eci(c.days_utc, config_.tt_minus_utc_s);
  c.sun_i = navigation::sun_direction_eci(c.days_utc + config_.tt_minus_utc_s / navigation::kSecondsPerDay);
  return c;
}

void DupsPointingController::navigate(const CycleContext& ctx, const CycleTime& when) noexcept {
  const SensorSamples& s = input_.samples();
  const double days_utc = when.days_utc;
  const Eigen::Matrix3d& c_ei = when.c_ei;
  const GnssReading& g = s.gnss.value;
  if (input_.healthy(Sensor::kGnss) && g.position_time_s == ctx.time_s && g.velocity_time_s == ctx.time_s) {
    orbit_.fix(g.position_ecef_m, g.velocity_ecef_m_s, c_ei, ctx.time_s);
  } else if (!input_.healthy(Sensor::kGnss)) {
    orbit_.invalidate();
  }
  orbit_.propagate_to(ctx.time_s);

  const double dt = have_time_ ? ctx.time_s - last_time_s_ : 0.0;
  have_time_ = true;
  last_time_s_ = ctx.time_s;
  const bool vectors = orbit_.valid() && input_.healthy(Sensor::kSunSensor) && s.sun.value.sun_valid &&
                       input_.healthy(Sensor::kMagnetometer);
  Eigen::Vector3d sun_i = Eigen::Vector3d::Zero(), field_i = Eigen::Vector3d::Zero();
  if (vectors) {
    sun_i = when.sun_i;
    const Eigen::Vector3d r_e = c_ei * orbit_.position_eci_m();
    field_i = c_ei.transpose() * navigation::field_ecef_t(config_.field, r_e, navigation::decimal_year(days_utc));
  }
  const Eigen::Vector3d omega = input_.healthy(Sensor::kGyro) ? s.gyro.value : Eigen::Vector3d::Zero();
  attitude_.update(omega, dt, vectors, s.sun.value.sun_b, s.field.value, sun_i, field_i, ctx.time_s,
                   parameters_.value(p_filter_gain_));
  if (attitude_.valid() && !acquired_reported_) {
    acquired_reported_ = true;
    events_.emit(EventId::kAttitudeAcquired);
  }
  if (!attitude_.valid()) acquired_reported_ = false;
}

double DupsPointingController::target_anomaly_rad(const GroundTarget& t, const Eigen::Matrix3d& c_ei) const noexcept {
  const Eigen::Vector3d& r = orbit_.position_eci_m();
  const Eigen::Vector3d h = r.cross(orbit_.velocity_eci_m_s()).normalized();
  const Eigen::Vector3d t_e(std::cos(t.latitude_rad) * std::cos(t.longitude_rad),
                            std::cos(t.latitude_rad) * std::sin(t.longitude_rad), std::sin(t.latitude_rad));
  const Eigen::Vector3d t_i = c_ei.transpose() * t_e;
  if (std::abs(std::asin(std::max(-1.0, std::min(1.0, t_i.dot(h))))) > config_.max_cross_track_rad) return kNan;
  const Eigen::Vector3d t_p = t_i - t_i.dot(h) * h;
  return std::atan2(t_p.cross(r).dot(h), t_p.dot(r));
}

void DupsPointingController::point(const CycleContext& ctx, const CycleTime& when) noexcept {
  const SensorSamples& s = input_.samples();
  const frames::OrbitFrame lvlh = frames::lvlh_from_state(orbit_.position_eci_m(), orbit_.velocity_eci_m_s());
  if (!lvlh.valid) return;
  const Eigen::Matrix3d& c_ei = when.c_ei;

  hexsat_attitude::AttitudeReference ref = hexsat_attitude::nadir_reference(lvlh);
  tracking_ = false;
  if (modes_.mode() == Mode::kGroundTracking) {
    const double window = config_.attitude.tracking_half_window_rad + config_.agt_margin_rad;
    double best = kNan;
    for (std::size_t i = 0; i < config_.target_count; ++i) {
      const double theta = target_anomaly_rad(config_.targets[i], c_ei);
      if (std::isfinite(theta) && std::abs(theta) <= window && !(std::abs(theta) >= std::abs(best))) best = theta;
    }
    if (std::isfinite(best)) {
      hexsat_attitude::OrbitConfig orbit = config_.attitude.orbit;
      orbit.semi_major_axis_m = orbit_.position_eci_m().norm();  // circular at the current radius
      orbit.eccentricity = 0.0;
      ref = hexsat_attitude::agt_reference(lvlh, hexsat_attitude::agt_profile(orbit, best), best);
      tracking_ = true;
    }
  }
  // Wear levelling: weighed against the flight direction of the previous cycle (the
  // summary is O(pixels), hence the check interval), never inside a tracking window.
  if (!tracking_ && orbit_period_s_ > 0.0 && wear_.check_due(ctx.time_s)) {
    const PropellantSummary p = account_.summary(scheduler_.table(), v_hat_b_, orbit_period_s_);
    const WearLevelDecision d = wear_.check(ctx.time_s, p.turn, p.levelled_n_s, attitude_error_rad_);
    if (d.turn) events_.emit(EventId::kWearLevelTurn, d.steps);
  }
  ref = hexsat_attitude::yawed(ref, wear_.yaw(ctx.time_s));
  hexsat_attitude::ControllerInput in{ref, attitude_.q_ib(), rate_filter_.value()};
  const hexsat_attitude::ControllerOutput out = controller_.update(in);
  torque_nm_ = out.torque_b_nm;
  attitude_error_rad_ = out.attitude_error_rad;

  // Drag compensation: thrust along the air-relative velocity, in body axes.
  const Eigen::Vector3d omega_e(0.0, 0.0, navigation::kEarthRotationRadS);
  const Eigen::Vector3d v_rel_i = orbit_.velocity_eci_m_s() - omega_e.cross(orbit_.position_eci_m());
  const double speed = v_rel_i.norm();
  const Eigen::Vector3d v_rel_b = attitude_.q_ib().conjugate() * v_rel_i;
  const Eigen::Vector3d v_hat_b = v_rel_b / speed;
  const OnboardDragConfig& dc = config_.drag;
  const double h_m = navigation::geodetic_altitude_m(c_ei * orbit_.position_eci_m());
  const double rho =
      harris_priester::density_kg_m3(h_m, orbit_.position_eci_m().normalized(), when.sun_i, dc.bulge_exponent);
  const free_molecular_drag::FlowParameters flow = free_molecular_drag::flow_parameters(
      speed, dc.temperature_k, dc.mean_molecular_mass_kg, dc.wall_temperature_k, dc.accommodation);
  const pixel_scheduler::SpacecraftConfig& sc = config_.scheduler.spacecraft;
  drag_n_ = parameters_.value(p_drag_scale_) *
            free_molecular_drag::hexagonal_plate_drag_n(v_rel_b, rho, flow, sc.side_length_m, sc.thickness_m).norm();
  if (mutants::active(Mutant::kNoDragComp)) drag_n_ = 0.0;
  account_.average_drag(drag_n_, ctx.period_s);
  v_hat_b_ = v_hat_b;
  const double r_m = orbit_.position_eci_m().norm();
  orbit_period_s_ = 2.0 * 3.14159265358979323846 * std::sqrt(r_m * r_m * r_m / config_.attitude.orbit.earth_mu_m3_s2);
  const bool exhausted = modes_.mode() == Mode::kDragCompExhausted;
  if (exhausted) owed_n_s_ = 0.0;
  const double demand_n =
      exhausted ? 0.0
                : std::max(0.0, std::min(drag_n_ + owed_n_s_ / dc.catch_up_time_s, dc.max_demand_ratio * drag_n_));
  force_n_ = demand_n * v_hat_b;

  last_firings_ = 0;
  if (!modes_.may_fire()) {
    owed_n_s_ = 0.0;
    return;
  }
  pixel_scheduler::Demand demand{};
  demand.force_b_n = force_n_;
  demand.torque_b_nm = torque_nm_;
  const double array_w =
      input_.healthy(Sensor::kSolarArray) ? s.array.value.power_w * parameters_.value(p_power_fraction_) : 0.0;
  const bool battery_usable = input_.healthy(Sensor::kBattery) &&
                              s.battery.value.state_of_charge_pct > config_.power.battery_reserve_pct;
  power_available_w_ = array_w + (battery_usable ? config_.power.battery_share_w : 0.0);
  demand.power_available_w = power_available_w_;
  demand.cycle_s = ctx.period_s;
  const pixel_scheduler::Schedule& plan = scheduler_.schedule(demand);
  account_.record_cycle(plan.firings.data(), plan.count);
  recorded_ = true;
  const pixel_scheduler::ScheduleStatus& st = plan.status;
  if (!st.demand_met && !shortfall_) {
    const std::int32_t bits = (st.infeasible_in_plane ? 1 : 0) | (st.infeasible_out_of_plane ? 2 : 0) |
                              (st.saturated_capacity ? 4 : 0) | (st.saturated_power ? 8 : 0) |
                              (st.saturated_simultaneous ? 16 : 0) | (st.invalid_demand ? 32 : 0) |
                              (st.solver_failed ? 64 : 0) |
                              (st.force_slack_b_n.squaredNorm() > 0.0 ? 128 : 0);
    events_.emit(EventId::kScheduleShortfall, bits);
  }
  shortfall_ = !st.demand_met;
  yaw_hold_n_s_ += st.force_slack_b_n.norm() * ctx.period_s;
  if (!exhausted) {
    owed_n_s_ = std::min(owed_n_s_ + (drag_n_ - st.force_delivered_b_n.dot(v_hat_b)) * ctx.period_s, dc.max_owed_n_s);
  }
  for (std::size_t i = 0; i < plan.count; ++i) {
    const pixel_scheduler::Firing& fr = plan.firings[i];
    msgs::DupsFireCommand m;
    m.pixel = fr.pixel;
    m.power_w = fr.power_w;
    m.duration_s = fr.duration_s;
    m.slot = static_cast<double>(i);
    m.sequence = sequence_++;
    Frame f;
    if (pack_frame(m, f) && output_.push(f)) ++last_firings_;
  }
  if (last_firings_ > 0) firing_time_s_ += ctx.period_s;
}

void DupsPointingController::run(const CycleContext& ctx) noexcept {
  const SensorSamples& s = input_.samples();
  for (std::size_t i = 0; i < s.dups_report_count; ++i) {
    const DupsPixelReport& r = s.dups_reports[i];
    if (r.pixel >= scheduler_.table().size()) continue;
    const bool was_failed = scheduler_.table().pixel(r.pixel).health == pixel_scheduler::PixelHealth::kFailed;
    if (r.health == 2 && !was_failed) {
      scheduler_.set_pixel_health(r.pixel, pixel_scheduler::PixelHealth::kFailed);
      events_.emit(EventId::kPixelFailed, r.pixel);
    }
    const double reported_kg = r.fuel_pct / 100.0 * config_.scheduler.spacecraft.pixel_mass_kg;
    const Reconciliation rec = account_.reconcile(r.pixel, scheduler_.table().pixel(r.pixel).fuel_kg, reported_kg);
    if (rec.mismatch) modes_.set_fault(Fault::kPropellant);
    if (rec.first_for_pixel) events_.emit(EventId::kPropellantMismatch, r.pixel);
    scheduler_.set_pixel_fuel_kg(r.pixel, reported_kg);
  }
  recorded_ = false;
  // The gyro's low-pass runs every cycle, so the PD finds it settled when pointing starts.
  if (input_.healthy(Sensor::kGyro)) {
    rate_filter_.update(s.gyro.value, ctx.time_s - rate_filter_time_s_);
    rate_filter_time_s_ = ctx.time_s;
  } else {
    rate_filter_.reset();
  }
  const CycleTime when = cycle_time(ctx);
  navigate(ctx, when);
  last_firings_ = 0;
  tracking_ = false;
  const Mode mode = modes_.mode();
  const bool compensating = mode == Mode::kNadirPointing || mode == Mode::kGroundTracking;
  if (!compensating && mode != Mode::kDragCompExhausted) {
    owed_n_s_ = 0.0;
    wear_.settle();
  } else if (!attitude_.valid() || !orbit_.valid()) {
    modes_.force(Mode::kSafe, ModeReason::kAttitudeLost);
  } else {
    point(ctx, when);
    if (compensating && ctx.time_s - last_exhaustion_check_s_ >= 1.0) {
      last_exhaustion_check_s_ = ctx.time_s;
      const PropellantSummary p = propellant_summary();
      if (p.exhausted) {
        events_.emit(EventId::kDragCompExhausted, static_cast<std::int32_t>(std::lround(1000.0 * p.levelled_n_s)));
        modes_.set_fault(Fault::kPropellant);
        modes_.request(Mode::kDragCompExhausted, ModeReason::kPropellantExhausted);
      }
    }
  }
  // A cycle that fired nothing still moves the account's lead window on.
  if (!recorded_) account_.record_cycle(nullptr, 0);
}

void DupsPointingController::write_book(PropellantBook& out) const noexcept {
  const pixel_scheduler::PixelTable& table = scheduler_.table();
  const double full_kg = config_.scheduler.spacecraft.pixel_mass_kg;
  const std::size_t n = std::min(table.size(), PropellantBook::kMaxPixels);
  out.pixels = static_cast<std::uint16_t>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const pixel_scheduler::Pixel& p = table.pixel(i);
    out.fuel[i] = static_cast<float>(std::min(1.0, std::max(0.0, p.fuel_kg / full_kg)));
    out.failed[i] = p.health == pixel_scheduler::PixelHealth::kFailed;
  }
}

bool DupsPointingController::restore_book(const PropellantBook& book) noexcept {
  if (book.pixels == 0 || book.pixels != scheduler_.table().size()) return false;
  const double full_kg = config_.scheduler.spacecraft.pixel_mass_kg;
  for (std::size_t i = 0; i < book.pixels; ++i) {
    scheduler_.set_pixel_fuel_kg(i, static_cast<double>(book.fuel[i]) * full_kg);
    if (book.failed[i]) scheduler_.set_pixel_health(i, pixel_scheduler::PixelHealth::kFailed);
  }
  return true;
}

PropellantSummary DupsPointingController::propellant_summary() const noexcept {
  return account_.summary(scheduler_.table(), v_hat_b_, orbit_period_s_);
}

PropulsionTelemetry DupsPointingController::propulsion() const noexcept {
  double fuel = 0.0;
  for (std::size_t i = 0; i < scheduler_.table().size(); ++i) fuel += scheduler_.table().pixel(i).fuel_kg;
  PropulsionTelemetry t{};
  t.fuel_pct = fuel_full_kg_ > 0.0 ? 100.0 * fuel / fuel_full_kg_ : 0.0;
  t.cathode_pct = 0.0;
  t.thruster_on = last_firings_ > 0;
  t.firing_time_s = firing_time_s_;
  return t;
}

}  // namespace pixelrig::fsw
