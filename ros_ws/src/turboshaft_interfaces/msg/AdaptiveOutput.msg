# The corrected onboard engine model's outputs for one measurement frame.
# Published by the slave (adaptive_model) on /adaptive/output.
std_msgs/Header header  # stamp copied from the EngineMeasurements it answers
float64 ng_pct          # Ng of the onboard model [% of rated]
float64 np_pct          # Np of the onboard model [% of rated]
float64 smc             # compressor stall margin (SMC) of the onboard model [1, fraction]
float64 hpp             # HPP, rotor power delivered by the onboard model [W]
bool valid              # false when the onboard model could not be solved for this frame

# Sensor validation (turboshaft.sensor_validation): each sensor found faulty, one line each, e.g.
# "T45 ERROR bias +9.8 K since 25.5 s" (WARN: suspected, not isolated; ERROR: isolated; one
# DiagnosticStatus per sensor on /diagnostics has the same)
string[] sensor_faults
bool held               # the estimates held at their values before a suspected sensor fault
