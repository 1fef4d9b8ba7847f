"""Thermodynamics: gas properties (:mod:`.gas`) and the atmosphere (:mod:`.atmosphere`)."""

from turboshaft.thermo import gas
from turboshaft.thermo.atmosphere import Atmosphere, isa, ram_inlet

__all__ = ["gas", "Atmosphere", "isa", "ram_inlet"]
