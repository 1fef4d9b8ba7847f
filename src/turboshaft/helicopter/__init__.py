"""UH-60A-class helicopter: rotor required power and the drive train to the engines."""

from turboshaft.helicopter.rotor import PowerBreakdown, RotorcraftParameters, UH60A, required_power

__all__ = ["PowerBreakdown", "RotorcraftParameters", "UH60A", "required_power"]
