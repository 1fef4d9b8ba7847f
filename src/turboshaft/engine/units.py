"""Conversion factors from the US customary units of NASA TM-100991 to SI. Used only where
report data are loaded (maps, Table A.1 and Table B.1 constants)."""

LBM = 0.45359237            # kg per lbm
PSI = 6894.757293168        # Pa per psi
RANKINE = 5.0 / 9.0         # K per deg R
BTU_PER_LBM = 2326.0        # J/kg per Btu/lbm (International Table Btu)
FT_LBF = 1.3558179483314    # N m (J) per ft lbf
SLUG_FT2 = 1.3558179483314  # kg m^2 per slug ft^2 (= ft lbf s^2)
HP = 745.69987158227        # W per mechanical horsepower
LB_PER_HR = LBM / 3600.0    # kg/s per lbm/hr
RPM = 2.0 * 3.141592653589793 / 60.0  # rad/s per rpm
T_STD = 288.15              # K, the report's reference temperature 518.67 degR
P_STD = 101325.0            # Pa, the report's reference pressure 14.696 psia (1 atm, rounded in print)
