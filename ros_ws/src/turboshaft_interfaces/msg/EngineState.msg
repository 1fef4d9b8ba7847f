# The host plant's full truth for one frame: flight condition, every station of the
# paper's Table 1, spool speeds, fuel flow, shaft power, SMC, HPP and the health in force.
# Published by the host (engine_plant) on /engine/state. The slave never reads it.
std_msgs/Header header

# Flight condition
float64 altitude        # H, flight altitude above sea level [m]
float64 forward_speed   # Vx, helicopter forward speed [m/s]
float64 climb_rate      # vertical speed, positive up [m/s]
float64 gross_mass      # helicopter gross mass [kg]
float64 delta_t         # ISA temperature deviation of the day [K]

# Station total temperatures [K] and total pressures [Pa], numbered as the paper's Table 1
float64 t2              # compressor inlet total temperature [K]
float64 p2              # compressor inlet total pressure [Pa]
float64 t3              # compressor outlet total temperature [K]
float64 p3              # compressor outlet total pressure [Pa]
float64 t4              # combustor outlet total temperature [K]
float64 p4              # combustor outlet total pressure [Pa]
float64 t41             # gas-generator turbine inlet total temperature [K]
float64 p41             # gas-generator turbine inlet total pressure [Pa]
float64 t42             # gas-generator turbine outlet total temperature [K]
float64 p42             # gas-generator turbine outlet total pressure [Pa]
float64 t43             # total temperature after the cooling-air re-entry behind the gas turbine [K]
float64 p43             # total pressure after the cooling-air re-entry behind the gas turbine [Pa]
float64 t44             # power-turbine inlet total temperature [K]
float64 p44             # power-turbine inlet total pressure [Pa]
float64 t45             # power-turbine outlet total temperature [K]
float64 p45             # power-turbine outlet total pressure [Pa]
float64 t46             # total temperature after the re-entry behind the power turbine [K]
float64 p46             # total pressure after the re-entry behind the power turbine [Pa]
float64 t8              # exhaust nozzle outlet total temperature [K]
float64 p8              # exhaust nozzle outlet total pressure [Pa]

# Spools, fuel and power
float64 ng_pct          # Ng, gas-generator rotor speed [% of rated]
float64 np_pct          # Np, power-turbine rotor speed [% of rated]
float64 fuel_flow       # Wf, fuel mass flow [kg/s]
float64 shaft_power     # power-turbine output shaft power [W]
float64 shaft_torque    # power-turbine output shaft torque [N m]
float64 smc             # compressor stall margin (SMC) [1, fraction]
float64 hpp             # HPP, helicopter rotor required power [W]

HealthParameters health # health parameters in force

# Sensor faults injected in the monitoring channels (what /engine/measurements carries; the
# engine control reads healthy sensors), one line each with its onset, e.g. "T45 bias +5 K since 30 s"
string[] sensor_faults
