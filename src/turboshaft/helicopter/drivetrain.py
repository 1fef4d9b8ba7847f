"""Drive train: both power turbines and the rotors on one shaft system through the gearbox.

Np = 100 % is 20,900 rpm at the power turbine (NASA TM-100991 Table A.1, NP*) and the main
rotor's nominal 27.0 rad/s (UH-60A), so the reduction ratio is 20,900 rpm / 27.0 rad/s = 81.06.
Each of the ``engines`` identical engines carries an equal share of the rotor load and of its
inertia (a symmetric twin: one engine is simulated, its partner is its mirror image).

Rotor inertia reflected to one power-turbine shaft: ``J_LOAD_PER_ENGINE`` is identified from the
report's three 2-DOF linear models (Figures B1, B3, B5, pdf pp. 68-70; their NP row is the
engine on the UH-60A's rotor load, J = JPT + Jload, Eq. 46): A_NP,NG = dQ_PT/dNG / J fixes J at
each trim (:func:`turboshaft.engine.linear.identify_load`: 0.797 / 0.747 / 0.802 kg m^2 at
hover / level 80 kt / descent 80 kt); their mean, 0.78 kg m^2, i.e. main and tail rotor
together 2 x 0.78 x 81.06^2 = 10,250 kg m^2 at the rotor. The fuel-to-Np gain b_NP is then a
prediction (hover: within 2 % of Figure B1's 0.2105e5 rpm/s per lbm/s; test).
"""

from __future__ import annotations

from dataclasses import dataclass

from turboshaft.engine.constants import NP_RATED
from turboshaft.helicopter.rotor import UH60A, RotorcraftParameters, per_engine_power

GEAR_RATIO = NP_RATED / UH60A.omega       # power-turbine speed / main-rotor speed [1]
J_LOAD_PER_ENGINE = 0.78                  # kg m^2 at the power-turbine shaft (identified, see above)


@dataclass(frozen=True)
class DriveTrain:
    """Rotor load as seen by one engine's power-turbine shaft."""

    rotor: RotorcraftParameters = UH60A
    gear_ratio: float = GEAR_RATIO
    J_load: float = J_LOAD_PER_ENGINE     # kg m^2

    def rotor_speed(self, w_pt: float) -> float:
        """Main-rotor speed [rad/s] for power-turbine speed ``w_pt`` [rad/s]."""
        return w_pt / self.gear_ratio

    def load(self, altitude: float, speed: float, climb_rate: float, w_pt: float,
             weight: float | None = None, delta_T: float = 0.0) -> tuple[float, float]:
        """(torque [N m] on one power-turbine shaft, power [W] one engine must deliver) for the
        flight condition (altitude [m], speed [m/s], climb rate [m/s], gross ``weight`` [N],
        default the paper's; ISA offset ``delta_T`` [K]: the day's density) and power-turbine
        speed ``w_pt`` [rad/s]: the rotor's aerodynamic torque at the rotor speed the shaft
        turns it at (profile torque falls with speed)."""
        P = per_engine_power(altitude, speed, climb_rate, weight=weight, omega=self.rotor_speed(w_pt), p=self.rotor,
                             delta_T=delta_T)
        return P / w_pt, P
