// propellant_account: fsw's own book of the HexSat DuPS's propellant, held against the
// thrusters' DupsStatus reports (docs/physics.md section 2, "Propellant endurance").
//
// The book is the pixel scheduler's table: schedule() lowers each fired pixel's fuel by
// what it commands (mdot_f P d). This account adds what a propellant system needs around
// it:
//   reconciliation  every DupsStatus report is compared with the book before the report
//                   replaces it (the report always wins: a pixel the plant says is spent is
//                   spent). The two may differ by the report's 0.1 % quantisation, by what
//                   fsw commanded of that pixel in the last kLeadCycles cycles (a report may
//                   have been sampled before or after those firings reached the plant), and
//                   by mismatch_pct of a pixel (configuration). Beyond that bound the
//                   report is a mismatch: counted, and the first one for each pixel is
//                   flagged so the caller raises one event per pixel, not one per cycle.
//   drag average    a first-order average of the on-board drag estimate, time constant
//                   drag_average_s (about an orbit): the endurance is quoted against the
//                   orbit's mean drag, not the instant's (edge-on and tracking differ tenfold).
//   summary         per side the propellant and the along-track impulse left at the current
//                   attitude; the plate's along-track impulse now, after the best yaw turn
//                   and levelled (dups_propellant.hpp); and the endurance: the levelled
//                   impulse over the mean drag, in seconds and in orbits; exhausted when the
//                   levelled along-track impulse is below exhausted_below_n_s.
// No heap, no exceptions, bounded loops (the summary is O(pixels): once a cycle at most).
#pragma once

#include <Eigen/Core>
#include <array>
#include <bitset>
#include <cstddef>
#include <cstdint>

#include "dups_propellant.hpp"
#include "pixel_scheduler.hpp"

namespace pixelrig::fsw {

struct PropellantAccountConfig {
  double mismatch_pct;         //!< [% of a pixel] allowed beyond quantisation and lead, >= 0
  double exhausted_below_n_s;  //!< [N s] levelled along-track impulse that counts as none, >= 0
  double drag_average_s;       //!< [s] time constant of the drag average, > 0
};

//! The outcome of one DupsStatus report against the book.
struct Reconciliation {
  bool mismatch;         //!< |reported - booked| beyond the bound
  bool first_for_pixel;  //!< the first mismatch of this pixel since start-up
  double difference_kg;  //!< [kg] reported - booked (negative: the plant spent more)
  double bound_kg;       //!< [kg] the bound it was held to
};

struct PropellantSummary {
  dups_propellant::PropellantBudget budget;
  std::array<double, pixel_scheduler::kSides> side_along_track_n_s;  //!< [N s] at the current attitude
  double along_track_n_s;       //!< [N s] the plate, at the current attitude
  dups_propellant::TurnChoice turn;  //!< the best yaw turn and what it would give
  double levelled_n_s;          //!< [N s] every side spent while facing aft
  double drag_average_n;        //!< [N]
  double endurance_s;           //!< [s] levelled impulse / mean drag (+inf with no drag yet)
  double endurance_orbits;      //!< [orbits] endurance_s / orbit period
  std::size_t aft_side;         //!< the side facing aft now
  bool exhausted;               //!< levelled_n_s < exhausted_below_n_s
};

class PropellantAccount {
 public:
  inline static constexpr std::size_t kLeadCycles = 3;
  //! The report's fuel_pct quantum (msgs/pixelrig.dbc DupsStatus: 0.1 %).
  inline static constexpr double kReportQuantumPct = 0.1;

  //! False (and the account unusable) when a figure is out of range.
  bool init(const PropellantAccountConfig& config, double pixel_mass_kg, double mass_flow_per_w);

  //! Once per cycle, with the firings fsw commanded this cycle (none: an empty list).
  void record_cycle(const pixel_scheduler::Firing* firings, std::size_t count) noexcept;

  //! A DupsStatus report of pixel (< kMaxPixels) against booked_kg, fsw's fuel for it just
  //! before the report replaces it.
  Reconciliation reconcile(std::size_t pixel, double booked_kg, double reported_kg) noexcept;

  //! The drag estimate of this cycle, dt_s after the previous call (the first sets it).
  void average_drag(double drag_n, double dt_s) noexcept;

  //! The summary above for the table at flight direction v_hat_b (unit, body frame); with
  //! no flight direction (zero) the along-track figures are 0. orbit_period_s > 0.
  PropellantSummary summary(const pixel_scheduler::PixelTable& table, const Eigen::Vector3d& v_hat_b,
                            double orbit_period_s) const noexcept;

  std::uint32_t mismatches() const noexcept { return mismatches_; }
  double drag_average_n() const noexcept { return drag_average_n_; }
  //! [kg] what fsw commanded of pixel in the last kLeadCycles cycles.
  double recent_kg(std::size_t pixel) const noexcept;

 private:
  struct Commanded {
    std::uint16_t pixel;
    double kg;
  };
  PropellantAccountConfig config_{};
  double pixel_mass_kg_ = 0.0;
  double mass_flow_per_w_ = 0.0;
  std::array<std::array<Commanded, pixel_scheduler::kMaxFirings>, kLeadCycles> recent_{};
  std::array<std::size_t, kLeadCycles> recent_count_{};
  std::size_t newest_ = 0;
  std::bitset<pixel_scheduler::kMaxPixels> mismatched_;
  std::uint32_t mismatches_ = 0;
  bool have_drag_ = false;
  double drag_average_n_ = 0.0;
};

}  // namespace pixelrig::fsw
