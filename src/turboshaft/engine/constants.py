"""T700-GE-700 engine constants, from NASA TM-100991 Table A.1 (pdf p.55), in SI.

Each value is the report's, converted once here; the report's symbol is kept in the name.
Where the model departs from the report (real gas properties instead of its linear
enthalpy fits KH*, KT*), the report constant that is no longer needed is not carried.
"""

from turboshaft.engine import units as u

# Rotor speeds that define 100 % (Table A.1: NG* = 44700 rpm, NP* = 20900 rpm)
NG_RATED = 44700.0 * u.RPM        # rad/s
NP_RATED = 20900.0 * u.RPM        # rad/s

# Rotor inertias (Table A.1: JGT = 0.0445, JPT = 0.062 ft lbf s^2)
J_GG = 0.0445 * u.SLUG_FT2        # kg m^2, gas-generator spool
J_PT = 0.062 * u.SLUG_FT2         # kg m^2, power-turbine spool alone (rotor reflected comes from the helicopter)

# Power-turbine damping of Eq. (41) (Table A.1: Kdamp = 0.06854 ft lbf s/rad)
K_DAMP = 0.06854 * u.FT_LBF       # N m s/rad

# Bleeds (Table A.1, Eqs. 16 and 44): Kb1 fraction of the cooling bleed B3 that re-enters at
# station 4.5; Kb3 station-3 bleed coefficient.
K_B1 = 0.7826                     # 1
K_B3 = 0.0025                     # 1

# Compressor static/total pressure ratio at station 3, Eq. (4) (Table A.1: KPS3 = 0.956)
K_PS3 = 0.956                     # 1

# Interstage-bleed torque split of Eq. (39) (Table A.1: KQC1 = 0.71, KQC2 = 0.29), with the
# report's station enthalpy fits H2 = KH2 T2 and H3 = KH31 T3 + KH32 (Table A.1), used only to
# place the stage-4 bleed enthalpy (see compressor.stage4_bleed_temperature).
K_QC1 = 0.71                      # 1
K_H31 = 0.2496 * u.BTU_PER_LBM / u.RANKINE   # J/(kg K)
K_H32 = -8.4 * u.BTU_PER_LBM                 # J/kg

# Combustor pressure-loss constant of Eq. (18): WA31^2 = P3 (P3 - P41) / (Kd T3)
# (Table A.1: Kd = 0.03045 lbf s^2 / (lbm in^4 degR) in the report's units lbm/s, psia, degR).
# In SI: P3 - P41 = K_D * T3 * WA31^2 / P3 with T3 in K, WA31 in kg/s, pressures in Pa.
K_D = 0.03045 * (1.0 / u.RANKINE) * u.PSI**2 / u.LBM**2   # Pa^2 s^2 / (kg^2 K)

# Turbine "critical velocity" temperature parameters of Eqs. (25) and (31):
# theta = KTH1 T + KTH2 (Table A.1: KTH411 = KTH451 = 0.0018326 1/degR, KTH412 = KTH452 = 0.0856)
K_TH1 = 0.0018326 / u.RANKINE     # 1/K
K_TH2 = 0.0856                    # 1

# Gas-generator turbine flow constant of Eq. (28): W41 = KWGT P41 / sqrt(theta41)
# (Table A.1: KWGT = 0.0876 lbm/(s psia)); the same psia -> Pa factor converts f9's W45c.
K_WGT = 0.0876 * u.LBM / u.PSI    # kg/(s Pa)
FLOW_PER_PSIA = u.LBM / u.PSI     # kg/(s Pa) per (lbm/s per psia), for the f9 map

# Heating value of the fuel: thermo.species_data.FUEL_LHV (Table A.1 HVF = 18300 Btu/lbm).

# Enthalpy ratio of the re-entry ahead of the power turbine, Eq. (29) H45 = KH45 H44 (Table A.1);
# used by the report's gas relations (engine.gas_model.ReportGas); the real-gas model mixes
# the cooling air instead, with STATION43_ENTHALPY_LOSS below. The report's other station fits
# (KH2, KH41*, KT41*, KT45*, KT49*) live with ReportGas, their only user.
K_H45 = 0.9623                    # 1


# Heat-sink constant of Eq. (51), tau1 = c_m M / hA = TCT41 sqrt(T41) / W41 (T41 in degR, W41 in
# lbm/s; Table A.1: TCT41 = 0.29). The scan of Eq. (51) is not legible beyond "TCT41 ... / W41";
# the text says the time constant "is a function of mass flow and gas temperature", and the
# square root of T41 is the form in which the printed constant fits the report's own
# three-state models (Figs B7, B9, B11): fitting TCT41 to their T41 rows (A, b and d) gives
# 0.272 / 0.295 / 0.265 at hover / level / descent, 0.275 over all three (rms 9 % over the 12
# elements; with real gas 0.280 / 0.291 / 0.255; engine.linear.fit_tct41, test:
# tests/engine/test_linear.py). The Eq. 53 reading
# (f_hs / W41 in lbm/s is seconds) is checked the same way: fitting tau1 and tau2 freely at each
# trim gives tau2 - tau1 = 0.83 / 1.23 / 1.64 s against f_hs / W41 = 1.01 / 1.21 / 1.46 s.
TCT41 = 0.29 * u.LBM / u.RANKINE**0.5      # kg/(s K^0.5) x s: tau1 [s] = TCT41 sqrt(T41 [K]) / W41 [kg/s]

# Volume coefficients of the intervolume pressure dynamics, Eqs. (42)-(44):
# dP/dt = Kv T (W_in - W_out) (Table A.1: Kv3 = 0.97, Kv41 = 6.17, Kv45 = 13.63
# lbf/(in^2 lbm degR), with T in degR, W in lbm/s, P in psia). Used only by the full-dynamics
# (5- and 6-DOF) linear models: the transient keeps the report's quasi-steady volumes.
K_V3 = 0.97 * u.PSI / (u.LBM * u.RANKINE)     # Pa/(kg K)
K_V41 = 6.17 * u.PSI / (u.LBM * u.RANKINE)    # Pa/(kg K)
K_V45 = 13.63 * u.PSI / (u.LBM * u.RANKINE)   # Pa/(kg K)


# --- Calibrated (not in the report): the real-gas model only --------------------------------
# The report's cycle uses linear enthalpy fits (KH*, KT*: engine.gas_model.ReportGas, the
# default, which needs nothing calibrated). The real-gas option (engine.gas_model.RealGas) uses
# the report's maps with real-gas properties; two constants absorb the difference; both were
# fitted to NASA TM-100991 Table B.1 (pdf p.67), all three trims
# (test: tests/engine/test_calibration.py):
#
# Enthalpy lost at the cooling re-entry ahead of the power turbine (paper's station 43), as a
# fraction of the adiabatically mixed sensible enthalpy. It plays the part of the report's
# Eq. (29) H45 = KH45 H44 (KH45 = 0.9623), which removes more enthalpy than mixing in its
# Kb1 B3 cooling air alone would. Fitted to T45 (the report's power-turbine inlet).
STATION43_ENTHALPY_LOSS = 0.02    # 1
# Scale on the combustor efficiency map f6: with real-gas enthalpies the same T41 needs less
# fuel than with the report's fits. Fitted to the fuel flows.
COMBUSTOR_EFFICIENCY_SCALE = 0.985  # 1
