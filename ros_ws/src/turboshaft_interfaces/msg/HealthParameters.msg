# The six engine health parameters: fractional modifiers applied as map scalers.
# -0.01 means a 1 % change. Sign convention of the paper (Li et al., Chinese Journal of
# Aeronautics 2013): losses are negative, the power-turbine flow capacity grows (positive)
# with erosion. The paper estimates d_com, d_gas and d_pow.
float64 d_com        # compressor corrected-flow modifier (D_com, 0 to -0.03) [1]
float64 d_com_eff    # compressor isentropic-efficiency modifier [1]
float64 d_gas_flow   # gas-generator turbine flow-capacity modifier [1]
float64 d_gas        # gas-generator turbine isentropic-efficiency modifier (D_gas, 0 to -0.03) [1]
float64 d_pow        # power-turbine flow-capacity modifier (D_pow, 0 to +0.03) [1]
float64 d_pow_eff    # power-turbine isentropic-efficiency modifier [1]
