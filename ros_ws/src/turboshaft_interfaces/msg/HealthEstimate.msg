# The slave's estimate of the engine health parameters for one measurement frame.
# Published by the slave (adaptive_model) on /adaptive/health.
std_msgs/Header header          # stamp copied from the EngineMeasurements it answers
HealthParameters health         # estimated parameters; those not estimated stay 0 [1]
HealthParameters sd             # one standard deviation of each estimated parameter [1]: the filter's standard
                                # error of its mean, or a Kalman filter's covariance; NaN where not known
                                # (the first second of a run, a parameter not estimated)
string[] estimated              # names of the fields of health that were estimated (e.g. d_com, d_gas, d_pow)
string method                   # estimator that produced it (mrr, rr, lssvr, bpnn, ekf)
float64 compute_time            # estimator wall-clock compute time for this frame [s]
bool in_envelope                # true when the operating point lies inside the trained envelope
