// dups_pointing: the HexSat's pointing modes -- navigation (navigation.hpp), the attitude
// references and controller (firmware/algorithms/hexsat_attitude), drag compensation, and
// the DuPS pixel scheduler (firmware/algorithms/pixel_scheduler) -> DupsFireCommand frames.
//
// Every cycle (all modes, so the estimate is ready when a pointing mode is entered):
//   orbit     a new GNSS fix (position and velocity accepted this cycle) resets the ECI
//             state (ECEF -> ECI at the fix's time); between fixes two-body propagation;
//   attitude  gyro propagation, corrected by TRIAD (sun, field) whenever the sun sensor
//             sees the Sun and sun sensor and magnetometer are healthy; the reference
//             vectors: the Sun from the epoch (fsw.navigation.epoch_utc + the cycle clock),
//             the field from the degree-8 IGRF at the estimated position.
// In nadir_pointing and ground_tracking:
//   reference nadir (Eqs. 19-23) from the estimated LVLH frame; in ground_tracking, while
//             the nearest configured target is within the tracking window (+- 2 deg of true
//             anomaly, hexsat_attitude) plus agt_margin on either side (time to slew in and
//             out), the AGT reference (Eqs. 24-30) for that target, else nadir (edge-on,
//             the minimum-drag attitude between targets);
//   torque    the attitude controller (feed-forward + PD, saturated to Eqs. 16-17);
//   force     drag compensation along the air-relative velocity. The on-board estimate D:
//             Sentman's free-molecular drag on all eight sides of the plate at its
//             estimated attitude (docs/physics.md Eq. 18, free_molecular_drag; edge-on, the
//             facesheets' shear is most of it) in a Harris-Priester atmosphere
//             (harris_priester: mean solar activity, diurnal bulge from the Sun's
//             direction) of an assumed temperature and composition, times
//             drag_compensation_scale (parameter: the ground trims it). Whatever the
//             DuPS could not deliver (no power: an empty battery at night) is owed:
//             owed += (D - delivered along v) cycle, and the demand is
//             D + owed / catch_up_time, at most max_demand_ratio D, never below 0 -- the
//             orbit-average compensation that docs/physics.md's Eqs. 31-33 budget. The owed
//             impulse is cleared outside the pointing modes and whenever firing is off;
//   power     the solar array's measured power times dups_power_fraction (parameter),
//             plus the battery's share (fsw.power.battery_share_w) while BatteryStatus is
//             healthy and its state of charge above battery_reserve_pct: below the
//             reserve, or with no fresh report, the DuPS lives on the array alone and
//             the store is left to the avionics;
//   firing    only when the interlock allows (armed AND fire-enabled): the scheduler's
//             firings for the next cycle, one DupsFireCommand each (slot = its index).
//             With only adjacent sides left the scheduler may hold yaw by delivering an
//             in-plane force off the demand (pixel_scheduler.in_plane_force_slack_n):
//             summed as yaw_hold_impulse_n_s (HkPower), bit 128 of ScheduleShortfall.
// No attitude (never determined, or no fix for max_unaided_s) or no orbit in a pointing
// mode: safe (kAttitudeLost). Entering a pointing mode needs both (ModeListener).
// Exhaustion: once a second in nadir_pointing and ground_tracking the account says whether
// any along-track impulse is left (levelled, every side turned aft in turn); when none is,
// event DragCompExhausted, fault bit kPropellant, and mode drag_comp_exhausted: the nadir
// reference held with whatever pixels remain (the facesheets: tilt, not yaw), no drag
// demand and nothing owed. The owed impulse is capped at fsw.drag.max_owed_n_s in every
// mode, so neither the demand nor HkPower.owed_impulse_n_s grows without bound.
// DupsStatus reports: a failed pixel is never fired again (PixelFailed event); reported
// fuel replaces the scheduler's estimate, after the propellant account has held it against
// fsw's own book (propellant_account.hpp): beyond the bound, event PropellantMismatch (the
// first per pixel) and the fault bit kPropellant. The account also averages the drag
// estimate and sums the propellant and along-track impulse per side (propellant()).
// Wear levelling (wear_levelling.hpp): every check interval, outside a tracking window, the
// account's best yaw turn is weighed; a turn worth its hysteresis is flown on top of the
// mode's reference (event WearLevelTurn), and its yaw held afterwards.
// No heap, no exceptions after construction (the scheduler and pixel table, ~400 kB, live
// in this object: construct it on the heap at start-up).
#pragma once

#include <array>
#include <cstdint>

#include "bus_input.hpp"
#include "executive.hpp"
#include "frames/lvlh.hpp"
#include "hexsat_attitude.hpp"
#include "modes.hpp"
#include "navigation.hpp"
#include "parameter_file.hpp"
#include "parameters.hpp"
#include "pixel_scheduler.hpp"
#include "propellant_account.hpp"
#include "telemetry.hpp"
#include "wear_levelling.hpp"

namespace pixelrig::fsw {

struct GroundTarget {
  double latitude_rad;   //!< geocentric
  double longitude_rad;  //!< east
};

//! fsw's on-board drag estimate and its compensation (see "force" above).
struct OnboardDragConfig {
  double temperature_k;              //!< [K] assumed temperature of the atmosphere
  double mean_molecular_mass_kg;     //!< [kg] assumed mean molecular mass
  double wall_temperature_k;         //!< [K] T_w of the plate
  double accommodation;              //!< [-] alpha
  double bulge_exponent;             //!< [-] Harris-Priester n (2 low inclination .. 6 polar)
  double catch_up_time_s;            //!< [s] the owed impulse is repaid over this time
  double max_owed_n_s;               //!< [N s] the owed impulse is held at most this (HkPower's range)
  double max_demand_ratio;           //!< [-] demand at most this times D
};

//! What the DuPS may take from the battery (see "power" above).
struct OnboardPowerConfig {
  double battery_share_w;      //!< [W] the DuPS' share of the battery's discharge power
  double battery_reserve_pct;  //!< [%] at or below, the DuPS takes nothing from it
};

struct DupsPointingConfig {
  pixel_scheduler::SchedulerConfig scheduler;
  hexsat_attitude::HexsatAttitudeConfig attitude;
  navigation::AttitudeConfig estimator;
  navigation::GeomagneticModel field;
  double epoch_days_utc;            //!< [days] since J2000.0 UTC at clock time 0
  double tt_minus_utc_s;            //!< [s]
  OnboardDragConfig drag;
  OnboardPowerConfig power;
  PropellantAccountConfig propellant;
  WearLevellingConfig wear_levelling;
  double agt_margin_rad;            //!< [rad] AGT reference this far beyond the window
  double max_cross_track_rad;       //!< [rad] a target further off the ground track is not on this pass
  // Three orbits of tracking at docs/physics.md's n_cycles (9 an orbit at 400 km, duty 0.2).
  static constexpr std::size_t kMaxTargets = 32;
  std::array<GroundTarget, kMaxTargets> targets;
  std::size_t target_count;
};

class DupsPointingController final : public Component, public ModeListener, public BookSource {
 public:
  //! Throws std::runtime_error at start-up if the scheduler or controller refuse the config.
  DupsPointingController(const DupsPointingConfig& config, const BusInput& input, ModeManager& modes,
                         const ParameterStore& parameters, EventQueue& events, Executive::OutputFrames& output);
  const char* name() const noexcept override { return "dups_pointing"; }
  void run(const CycleContext& ctx) noexcept override;
  bool may_enter(Mode to, ModeReason why) noexcept override;

  PropulsionTelemetry propulsion() const noexcept;
  bool attitude_valid() const noexcept { return attitude_.valid(); }
  bool orbit_valid() const noexcept { return orbit_.valid(); }
  const Eigen::Quaterniond& attitude_q_ib() const noexcept { return attitude_.q_ib(); }
  const Eigen::Vector3d& torque_demand_nm() const noexcept { return torque_nm_; }
  const Eigen::Vector3d& force_demand_n() const noexcept { return force_n_; }
  double attitude_error_rad() const noexcept { return attitude_error_rad_; }
  double drag_estimate_n() const noexcept { return drag_n_; }
  double owed_impulse_n_s() const noexcept { return owed_n_s_; }
  //! [N s] in-plane impulse the scheduler delivered off the demand to hold yaw (its force
  //! slack, pixel_scheduler.hpp), since boot.
  double yaw_hold_impulse_n_s() const noexcept { return yaw_hold_n_s_; }
  //! [W] the power the scheduler was given in the last pointing cycle.
  double power_available_w() const noexcept { return power_available_w_; }
  bool tracking_target() const noexcept { return tracking_; }
  std::size_t firings_last_cycle() const noexcept { return last_firings_; }
  const pixel_scheduler::PixelScheduler& scheduler() const noexcept { return scheduler_; }
  const PropellantAccount& account() const noexcept { return account_; }
  const WearLevelling& wear_levelling() const noexcept { return wear_; }
  //! The account's summary at the estimated flight direction (no direction before the first
  //! pointing cycle). O(pixels): for housekeeping, not every cycle.
  PropellantSummary propellant_summary() const noexcept;

  //! BookSource: every pixel's fuel (of a full pixel) and health, for the parameter file.
  void write_book(PropellantBook& out) const noexcept override;
  //! Start-up: the book of the parameter file becomes the scheduler's table (the account's
  //! book), so a restart keeps what was spent. False, and nothing changed, when the book is
  //! of another plate (its pixel count is not this table's); an empty book is no book.
  bool restore_book(const PropellantBook& book) noexcept;

 private:
  //! The cycle's clock in the frames both steps need, computed once per cycle.
  struct CycleTime {
    double days_utc;       //!< [days] since J2000.0 UTC
    Eigen::Matrix3d c_ei;  //!< ECEF from ECI
    Eigen::Vector3d sun_i; //!< unit Sun direction, ECI
  };
  CycleTime cycle_time(const CycleContext& ctx) const noexcept;
  void navigate(const CycleContext& ctx, const CycleTime& when) noexcept;
  void point(const CycleContext& ctx, const CycleTime& when) noexcept;
  //! Signed angle of the satellite past the target in the orbit plane, NaN if off track.
  double target_anomaly_rad(const GroundTarget& t, const Eigen::Matrix3d& c_ei) const noexcept;

  DupsPointingConfig config_;
  const BusInput& input_;
  ModeManager& modes_;
  const ParameterStore& parameters_;
  EventQueue& events_;
  Executive::OutputFrames& output_;
  std::size_t p_power_fraction_, p_drag_scale_, p_filter_gain_;

  navigation::OrbitEstimator orbit_;
  navigation::AttitudeEstimator attitude_;
  hexsat_attitude::AttitudeController controller_;
  hexsat_attitude::RateFilter rate_filter_;             //!< the gyro before the PD's damping
  double rate_filter_time_s_ = 0.0;                     //!< [s] its last sample's cycle
  pixel_scheduler::PixelScheduler scheduler_;
  PropellantAccount account_;
  WearLevelling wear_;
  Eigen::Vector3d v_hat_b_ = Eigen::Vector3d::Zero();  //!< air-relative flight direction, body
  double orbit_period_s_ = 0.0;                         //!< [s] of the estimated orbit
  bool recorded_ = false;                               //!< this cycle's firings are in the account
  bool have_time_ = false;
  double last_time_s_ = 0.0;
  double fuel_full_kg_ = 0.0;
  Eigen::Vector3d torque_nm_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d force_n_ = Eigen::Vector3d::Zero();
  double attitude_error_rad_ = 0.0;
  double drag_n_ = 0.0;
  double owed_n_s_ = 0.0;
  double yaw_hold_n_s_ = 0.0;
  double power_available_w_ = 0.0;
  bool tracking_ = false;
  double last_exhaustion_check_s_ = -1e300;
  bool acquired_reported_ = false;
  bool shortfall_ = false;
  std::size_t last_firings_ = 0;
  double firing_time_s_ = 0.0;
  std::uint8_t sequence_ = 0;
};

}  // namespace pixelrig::fsw
