"""The T700-class engine on the maps of NASA TM-100991: components, the matched engine (trims),
its transients and linear models.

``from turboshaft.engine import TurboshaftEngine, FlightCondition, Health`` gives what most
uses need; the modules hold the rest (:mod:`.engine`, :mod:`.dynamics`, :mod:`.linear`, ...).
(This file also makes the folder a regular package, so that a wheel built with setuptools'
``packages.find`` carries it.)
"""

from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import Health
from turboshaft.engine.stations import EngineState

__all__ = ["TurboshaftEngine", "FlightCondition", "Health", "EngineState"]
