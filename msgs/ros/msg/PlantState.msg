# Truth of the simulated spacecraft, published by sim_bridge on /plant/state every plant
# step (stamp = simulated time, as on /clock). Frames: ECI (J2000), body. The attitude
# quaternion follows the one convention of firmware/algorithms/frames/quaternion.hpp:
# Hamilton, scalar first, q_ib rotates body vectors into ECI (v_eci = q_ib * v_body * q_ib^-1).
Header header
uint32 step
string mission                    # cubedealps | hexsat | pogsat
float64[3] position_eci_m
float64[3] velocity_eci_m_s
float64[4] q_ib_wxyz
float64[3] omega_body_rad_s
float64 altitude_m                # above the reference ellipsoid
float64 shadow_fraction           # sigma: visible fraction of the solar disc (1 = full sun)
float64[3] sun_direction_body     # unit vector
float64[3] field_eci_t            # geomagnetic field at the spacecraft [T]
float64[3] field_body_t           # the same in the body frame: the Helmholtz cage's target [T]
float64 solar_array_power_w
float64 propellant_remaining_kg   # mission's main propellant (VAT fuel, DuPS pixels, Hall anode)
float64 battery_energy_j          # energy stored (0 without a battery) [J]
float64 battery_state_of_charge   # energy stored over capacity
float64 battery_power_w           # into the battery over the last step, - discharging [W]
float64[3] thrust_body_n          # thruster force this step, body frame
float64[3] torque_body_n_m        # total external torque this step, body frame
bool thruster_firing
# The run's totals so far, from the truth (sim_bridge/plant/plant/plant.hpp, RunTotals)
float64 firing_time_s             # time any thruster produced thrust [s]
float64 impulse_n_s               # integral of |thrust| dt [N s]
float64 impulse_along_track_n_s   # integral of thrust . v_hat dt (inertial velocity) [N s]
float64 propellant_used_kg        # integral of the actuators' mass flow [kg]
float64 drag_impulse_n_s          # integral of |drag| dt [N s]
float64 abs_omega_change_rad_s    # sum of |omega_k+1 - omega_k| [rad/s]
float64 firing_outside_cone_s     # Cube-de-ALPS: fired with the cup's true SN < SN_firing [s]
float64 firing_far_outside_cone_s # ... with the cup's true SN < 1 [s]
float64 firing_not_full_sun_s     # fired while sigma < 1 [s]
float64 dups_power_limited_s      # the DuPS got less power than its firings commanded [s]
float64 power_unmet_j             # load energy the battery could not give [J]
