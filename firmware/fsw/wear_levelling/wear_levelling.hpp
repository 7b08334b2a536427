// wear_levelling: when to turn the HexSat plate in yaw so that the side with the most
// propellant faces aft, and the yaw the pointing modes fly meanwhile (docs/physics.md
// section 2, "Propellant endurance").
//
// Why: drag compensation spends the aft side fully and its two neighbours at cos 60 deg
// (dups_propellant.hpp). Never turned, the plate delivers at most a third of its edge
// impulse along track; turned by 60 deg steps as sides deplete, all of it.
//
// The decision, every check_interval_s while no turn is flown (the propellant summary is
// O(pixels), so not every cycle):
//   trigger  the account's best turn (dups_propellant::best_turn over -2..3 steps) gains at
//            least min_gain of the levelled impulse left (all usable edge pixels: what the
//            plate can still give along track, turned as it should be), and at least
//            min_gain_n_s. The first is the hysteresis: a plate whose sides are nearly
//            level never turns back and forth, and a full plate spends a good part of its
//            aft side before the first turn (at 250 km, s = 0.8 m, 10 % is 0.4 N s, some
//            10 min of drag; 20 times longer at 400 km), rather than turning every few
//            minutes for a few per cent. The second keeps a nearly empty plate from turning
//            for crumbs: a 60 deg turn at 0.1 deg/s costs I_zz |dw| / (T_p s) ~ 1.7 kJ at
//            s = 0.8 m, about 3 pixels' propellant;
//   when     the attitude error is below max_error (a turn is not started mid-slew, while
//            tracking a ground target, or before the controller has settled);
//   turn     a rest-to-rest yaw profile (hexsat_attitude::YawTurn) within max_rate and
//            max_accel: the edge pixels give the yaw torque, and the scheduler keeps it
//            within the power available, as for any other torque.
// The yaw offset is held between turns (a multiple of 60 deg from the reference's own
// yaw) and flown on top of whichever reference the mode computes (hexsat_attitude::yawed).
// Leaving the pointing modes mid-turn completes the turn at once in the offset: the next
// pointing mode slews to it as to any reference.
// No heap, no exceptions.
#pragma once

#include <cstdint>

#include "dups_propellant.hpp"
#include "yaw_turn.hpp"

namespace pixelrig::fsw {

struct WearLevellingConfig {
  bool enabled;
  double check_interval_s;  //!< [s] > 0
  double min_gain;          //!< [-] >= 0: the hysteresis, a fraction of the levelled impulse left
  double min_gain_n_s;      //!< [N s] >= 0
  double max_error_rad;     //!< [rad] > 0: no turn started above this attitude error
  hexsat_attitude::YawTurnLimits limits;
};

//! What a check decided (for the caller's event).
struct WearLevelDecision {
  bool turn;           //!< a turn was started
  int steps;           //!< its 60 deg steps (0 without a turn)
  double gain_n_s;     //!< [N s] along-track impulse it gains
  double duration_s;   //!< [s] of the turn
};

class WearLevelling {
 public:
  //! False (and the levelling disabled) when a figure is out of range.
  bool init(const WearLevellingConfig& config) noexcept;

  //! True when a check is due at t_s: enabled, no turn in flight, the interval elapsed.
  bool check_due(double t_s) const noexcept;
  //! The check at t_s with the account's best turn, its levelled impulse (PropellantSummary)
  //! and the controller's attitude error.
  WearLevelDecision check(double t_s, const dups_propellant::TurnChoice& choice, double levelled_n_s,
                          double attitude_error_rad) noexcept;
  //! The yaw to fly at t_s (the offset, or the turn's profile while it lasts).
  hexsat_attitude::YawState yaw(double t_s) noexcept;
  //! Leaving the pointing modes: a turn in flight is taken as done.
  void settle() noexcept;

  bool turning() const noexcept { return turning_; }
  std::uint32_t turns() const noexcept { return turns_; }
  double offset_rad() const noexcept { return offset_rad_; }

 private:
  WearLevellingConfig config_{};
  bool ok_ = false;
  bool turning_ = false;
  bool have_checked_ = false;
  double last_check_s_ = 0.0;
  double offset_rad_ = 0.0;
  std::uint32_t turns_ = 0;
  hexsat_attitude::YawTurn turn_;
};

}  // namespace pixelrig::fsw
