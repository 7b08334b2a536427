// pixel_scheduler: the HexSat's DuPS scheduler. Each control cycle it turns a demanded body
// force (drag compensation, orbit control) and body torque (attitude) into pixel firings
// for the next cycle, at the least power, within the power available and the hardware's
// limit on simultaneous pixels, and says exactly what it delivers (docs/physics.md section 2).
//
// Pixels: pixel_layout.hpp (geometry, sign convention: thrust opposite to the plume).
// A pixel fired at power P for d seconds gives the impulse T_p P d along its thrust
// direction and burns mdot_f P d of propellant (mdot_f at 1 W, linear in P): a full
// pixel lasts m_pixel / (P mdot_f) s and always delivers J = T_p m_pixel / mdot_f.
//
// The decision
// ------------
// Edge pixels (in-plane thrust at z = 0) make only (F_x, F_y, tau_z); facesheet pixels
// (thrust +-z) only (F_z, tau_x, tau_y). With x_j the impulse of pixel j this cycle
// (cycle length dt), every firing runs the whole cycle at P_j = x_j / (T_p dt): the lowest
// peak power for the impulse, and all firings are concurrent (simultaneous count = number
// of firings, peak power = sum of P_j). Energy is sum(x_j) / T_p whatever the pixels, so
//
//   minimise   sum_j c_j x_j                         (c_j = 1 + tie-breaks, below)
//   subject to sum_j x_j d_j        = F dt           (edge rows F_x, F_y; face row F_z)
//              sum_j x_j (r_j x d_j) = tau dt        (edge row tau_z; face rows tau_x, tau_y)
//              sum_j x_j            <= T_p P_avail dt                 (power available)
//              0 <= x_j <= min(T_p m_j / mdot_f, T_p P_max dt)        (fuel, pixel power)
//
// a linear program (linear_program.hpp), solved exactly. Properties that follow:
//  * Least power: the LP optimum, to within the tie-breaks' 1e-5 relative.
//  * Largest moment arm for torque: torque per unit impulse is the arm, so the optimum
//    takes the corner pixels first (and, for pure force, the tie-break takes the pixels
//    nearest the side midpoints, keeping the long arms for torque).
//  * In-plane misalignment (Eq. 1), per config:
//      kTwoSideExact: the in-plane force is realised exactly; a direction between two
//        thrust directions fires the two adjacent sides (the LP's optimum), at
//        (sin(60deg - delta) + sin(delta)) / sin(60deg) times the power of an aligned force
//        (1 at delta = 0, 1.1547 at 30 deg).
//      kSingleSide: only the side nearest the demanded direction u fires, at
//        |F_u| / cos(delta) (Eq. 1, worst case 1.1547 at delta = 30 deg): the component
//        along u is met, the lateral |F_u| tan(delta) is accepted and reported; cheaper
//        (1/cos(delta) <= the two-side factor) when only the along-u component matters
//        (drag compensation).
//  * Spent and failed pixels are never candidates; use is spread over symmetric pixels by
//    a tie-break favouring the least-used pixel (c_j += 1e-7 * used fraction), which makes
//    the symmetric choices take turns cycle by cycle (least-used first).
// Candidates: on each straight segment of a line the pixels' columns are collinear, so
// the segment's two usable end pixels span it; the LP starts from those (at most 56) and
// adds the next pixel inwards whenever one reaches its fuel or power bound (column
// generation), so bounds never cause a false shortfall while another pixel could help.
//
// Shortfalls are explicit, never silent (ScheduleStatus):
//  * infeasible_in_plane / _out_of_plane: no usable pixel can produce that part's demanded
//    direction (e.g. every pixel that pushes +x has failed, or all are spent); that part is
//    not fired, the other still is. This is how the scheduler reports "exhausted".
//  * saturated_capacity: the usable pixels hold too little fuel (or pixel power) for the
//    whole demand this cycle: the part is delivered scaled, in its demanded direction.
//  * saturated_power: the power available is short: the whole demand is scaled by the
//    same delivered_fraction (direction kept), using all the power available.
//  * saturated_simultaneous: the optimum needs more pixels than the hardware can fire at
//    once. Equal-power alternatives often differ in pixel count (a pure z torque from two
//    opposite sides or three at 120 deg), so the scheduler first re-plans leaving out one
//    firing's line at a time (at most 4 rounds) and keeps the plan with the fewest pixels
//    that delivers as much; only if that is still too many are the largest firings kept
//    (flagged, and what they deliver reported).
//  * Yaw held on adjacent sides (in_plane_force_slack_n > 0): when the exact in-plane
//    wrench cannot be made -- only two adjacent sides have propellant, so every firing adds
//    force inside their 60 deg wedge and no pure tau_z exists -- the least-power LP may
//    deliver an in-plane force off the target by up to that bound (|dF_x|, |dF_y| each at
//    most slack / sqrt 2, so |dF| <= slack), rather than drop the torque and let yaw
//    drift. Slack costs 100 per unit impulse against a pixel's ~1, so it is taken only
//    where nothing exact exists (and a plan with less slack is always preferred). A
//    torque that needs more force than the bound is scaled to what the bound allows
//    (saturated_capacity, in_plane_fraction), never dropped whole. force_slack_b_n
//    reports what was accepted, and demand_met is then false.
// In every case the status carries the delivered force and torque (cycle means), computed
// from the firings themselves; demand_met says they equal the target within
// delivery_tolerance (relative, on (F, tau/s)).
//
// Bookkeeping: schedule() commits what it commands: it lowers the fuel of the pixels it
// fires by mdot_f P d. Measured status overrides it: set_pixel_health() (a failed pixel)
// and set_pixel_fuel_kg().
//
// No heap, no exceptions, no OS after init(); bounded loops; the scheduler object holds
// the pixel table and the LP's workspace (about 200 kB at the default capacity): give it
// static storage on a small target.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>

#include "linear_program.hpp"
#include "pixel_layout.hpp"

namespace pixelrig::pixel_scheduler {

inline constexpr std::size_t kMaxFirings = 32;      //!< capacity of one cycle's firing list
inline constexpr std::size_t kMaxCandidates = 120;  //!< LP columns (pixels) per cycle
inline constexpr std::size_t kSegments = kEdgeLines + 2 * kFacesheetLines;

enum class InPlaneMode : std::uint8_t { kTwoSideExact, kSingleSide };

struct SchedulerConfig {
  SpacecraftConfig spacecraft;
  std::size_t max_simultaneous_pixels;  //!< [pixels] the hardware's limit, 1 .. kMaxFirings
  double pixel_power_max_w;             //!< [W] most power one pixel may take
  InPlaneMode in_plane_mode;
  double delivery_tolerance;            //!< [-] relative tolerance of demand_met, (0, 0.1]
  double in_plane_force_slack_n;        //!< [N] in-plane force the plan may deliver off the
                                        //!< target when nothing exact exists, >= 0 (0: never)
};

struct Demand {
  Eigen::Vector3d force_b_n;   //!< [N] body force, mean over the cycle
  Eigen::Vector3d torque_b_nm; //!< [N m] body torque about the centre of mass
  double power_available_w;    //!< [W] power the pixels may draw this cycle (>= 0)
  double cycle_s;              //!< [s] length of the cycle the firings fill (> 0)
};

struct Firing {
  std::uint16_t pixel;  //!< table index
  double power_w;       //!< [W]
  double duration_s;    //!< [s] from the start of the cycle
};

struct ScheduleStatus {
  bool demand_met;               //!< delivered == target within delivery_tolerance
  bool invalid_demand;           //!< non-finite values, cycle <= 0 or power < 0: no firing
  bool infeasible_in_plane;      //!< (F_x, F_y, tau_z) direction not producible
  bool infeasible_out_of_plane;  //!< (F_z, tau_x, tau_y) direction not producible
  bool saturated_capacity;       //!< pixels' fuel / power cap too small this cycle
  bool saturated_power;          //!< power available too small
  bool saturated_simultaneous;   //!< simultaneous-pixel limit cut the delivery
  bool solver_failed;            //!< LP iteration limit (never seen; no firing)
  double in_plane_fraction;      //!< [-] share of the (F_x, F_y, tau_z) target delivered
  double out_of_plane_fraction;  //!< [-] share of the (F_z, tau_x, tau_y) target delivered
  double misalignment_rad;       //!< [rad] kSingleSide: angle of u off the fired side
  Eigen::Vector3d force_target_b_n;     //!< [N] demand after the in-plane mode (== demand
                                        //!< in kTwoSideExact)
  Eigen::Vector3d force_delivered_b_n;  //!< [N] cycle mean, from the firings
  Eigen::Vector3d torque_delivered_b_nm;//!< [N m] cycle mean, from the firings
  Eigen::Vector3d force_slack_b_n;      //!< [N] in-plane force the plan accepted off the
                                        //!< target it was solved for (delivered - target,
                                        //!< the target scaled by a shortfall's fraction,
                                        //!< before a simultaneity cut; z = 0), |.| <=
                                        //!< in_plane_force_slack_n
  double power_w;                //!< [W] peak = sum of the firings' powers
  double energy_j;               //!< [J] this cycle
};

struct Schedule {
  std::array<Firing, kMaxFirings> firings;
  std::size_t count;
  ScheduleStatus status;
};

enum class InitStatus : std::uint8_t {
  kOk,
  kInvalidSpacecraft,
  kTooManyPixels,
  kNoPixels,
  kInvalidScheduler,  //!< max_simultaneous_pixels, pixel_power_max_w or tolerance out of range
};

class PixelScheduler {
 public:
  //! Builds the pixel table from the side length (all pixels full and healthy).
  InitStatus init(const SchedulerConfig& config);

  //! The per-cycle call: plans the next cycle's firings for the demand and commits their
  //! fuel use. The reference stays valid until the next call.
  const Schedule& schedule(const Demand& demand);

  const PixelTable& table() const { return table_; }
  const SchedulerConfig& config() const { return config_; }

  //! Measured status (e.g. FDIR found a pixel dead): a failed pixel is never fired again.
  void set_pixel_health(std::size_t pixel, PixelHealth health);
  //! Measured / ground-updated remaining propellant [kg], clamped to [0, m_pixel].
  void set_pixel_fuel_kg(std::size_t pixel, double fuel_kg);

 private:
  using Wrench = Eigen::Matrix<double, 6, 1>;  // rows: Fx, Fy, tau_z/s | Fz, tau_x/s, tau_y/s
  enum class LpKind : std::uint8_t { kMinEnergy, kMaxFractionPart, kMaxFractionPower };

  struct Segment {
    std::uint16_t first, end;  // pixel index range [first, end), ordered from the line start
    std::uint16_t lo, hi;      // untaken range [lo, hi) this cycle
    std::uint8_t part;         // 0 edge (in-plane), 1 facesheet (out-of-plane)
  };
  struct Candidate {
    std::uint16_t pixel;
    std::uint8_t segment;
    bool from_front;
    std::uint8_t part;
  };
  struct Solution {
    std::array<double, kMaxCandidates> impulse_n_s;  // per candidate
    std::array<Candidate, kMaxCandidates> candidates;
    std::size_t count;
    bool infeasible[2];
    double part_fraction[2];
    double power_fraction;
    Eigen::Vector2d force_slack_n;  // [N] delivered - target, in-plane, from the slack columns
    bool capacity_limited;
    bool power_limited;
    bool failed;
  };

  bool usable(std::size_t pixel) const;
  void start_candidates();
  bool take(std::size_t segment, bool front);
  void column(std::size_t candidate, Eigen::Matrix<double, 7, 1>* out) const;
  LpResult run_lp(LpKind kind, int part, const Wrench& target, double budget);
  LpResult solve_assembled(LpKind kind, int part, const Wrench& target, double budget);
  void solve_cycle(const Wrench& demand, double budget, Solution* out);
  static bool worse(const Solution& a, const Solution& b);
  void finish(const Solution& sol, bool truncate);

  static constexpr std::int16_t kSlackColumn = -1;  // LP column of the power row's slack
  static constexpr std::int16_t kAlphaColumn = -2;  // LP column of the delivered fraction
  // LP columns of the in-plane force slack: -3 - (2 axis + (negative ? 1 : 0)), axis 0 x, 1 y.
  static constexpr std::int16_t kForceSlackColumn = -3;
  static constexpr int kForceSlackColumns = 4;

  SchedulerConfig config_{};
  PixelTable table_;
  std::array<Segment, kSegments> segments_{};
  std::array<Candidate, kMaxCandidates> candidates_{};
  std::size_t candidate_count_ = 0;
  std::uint32_t excluded_lines_ = 0;  // bit l: line l left out this cycle (simultaneity)
  std::array<double, kMaxCandidates> upper_n_s_{};  // per candidate bound [N s]
  std::array<std::int16_t, kLpMaxCols> lp_column_{};  // LP column -> candidate (or slack, alpha)
  Eigen::Index lp_columns_ = 0;
  Eigen::Vector3d target_torque_ = Eigen::Vector3d::Zero();
  // Per-cycle constants.
  double cycle_s_ = 0.0, unit_n_s_ = 1.0, pixel_cap_n_s_ = 0.0;
  LinearProgram lp_;
  Solution current_{}, best_{}, trial_{};
  Schedule schedule_{};
};

}  // namespace pixelrig::pixel_scheduler
