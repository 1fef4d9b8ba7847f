"""UH-60A-class helicopter: rotor required power and the drive train to the engines."""

from turboshaft.helicopter.rotor import UH60A, PowerBreakdown, RotorcraftParameters, required_power

__all__ = ["PowerBreakdown", "RotorcraftParameters", "UH60A", "required_power"]
