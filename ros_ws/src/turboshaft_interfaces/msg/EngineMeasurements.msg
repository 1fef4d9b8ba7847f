# One frame of the thirteen sensor signals: the paper's parameter selection (H, Vx, Ng, Np, p3,
# p44, T44, T45), the engine inlet total temperature T2 (what tells a hot day from a
# deteriorated engine), the compressor outlet total temperature T3 (which reads the day too) and
# the metered fuel flow Wf (what the engine control meters; read by the sensor validation) and a
# second Ng pickup, Ng2 (read by the sensor validation; it stands in for a faulty Ng) and the
# power turbine's output torque (the load-share torque sensor; read by the sensor validation).
# Published by the host (engine_plant) on /engine/measurements every 50 ms frame.
std_msgs/Header header
float64 altitude        # H, flight altitude above sea level [m]
float64 forward_speed   # Vx, helicopter forward speed [m/s]
float64 ng_pct          # Ng, gas-generator rotor speed [% of rated]
float64 np_pct          # Np, power-turbine rotor speed [% of rated]
float64 p3              # compressor outlet total pressure [Pa]
float64 p44             # power-turbine inlet total pressure [Pa]
float64 t44             # power-turbine inlet total temperature [K]
float64 t45             # power-turbine outlet total temperature [K]
float64 t2              # T2, engine inlet total temperature [K]
float64 t3              # T3, compressor outlet total temperature [K]
float64 wf              # Wf, metered fuel flow [kg/s]; NaN: the host has no reading of it
float64 ng2_pct         # Ng2, the second gas-generator speed pickup [% of rated]; NaN: no reading of it
float64 torque          # power-turbine output torque [N m]; NaN: no reading of it
