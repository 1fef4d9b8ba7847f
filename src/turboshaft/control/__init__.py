"""Engine controller (power-turbine speed governor with limits) and flight scenarios."""
