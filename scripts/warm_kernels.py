"""Compile the engine's kernels into their on-disk cache (:func:`turboshaft.jit.cache_root`), so that the
first run after `make venv` does not compile: every solve the engine offers, with both gas
models, once, the adaptive model's frame and the host plant's. Prints how long it took (docs/design/compiled-core.md)."""

from __future__ import annotations

import time

import numpy as np


def main() -> None:
    t0 = time.perf_counter()
    from turboshaft.adaptive import AdaptiveModel
    from turboshaft.engine.condition import FlightCondition
    from turboshaft.engine.dynamics import EngineTransient
    from turboshaft.engine.engine import TurboshaftEngine
    from turboshaft.engine.health import Health
    from turboshaft.engine.matching import TRIM_AT_SPEED
    from turboshaft.engine.mixer import mix
    from turboshaft.estimation.filters import make_filter
    from turboshaft.estimation.registry import TRACKING_FILTER
    from turboshaft.thermo import gas

    cond = FlightCondition(300.0, 25.0, 5.0)
    for model in ("report", "real"):
        eng = TurboshaftEngine(gas=model)
        st = eng.trim(cond, power=400e3, health=Health(D_com=-0.01, D_com_eff=-0.01))
        eng.trim(cond, wf=st.Wf)
        st = eng.trim_at_speed(cond, st.Ng, 100.0)
        eng.along_fuel(cond, st, 0.01)
        eng.jacobian(TRIM_AT_SPEED, cond, {"NGc": st.NGc}, [st.ps3 / st.p2, st.p44 / st.p41, st.Wf])
        eng.residuals(TRIM_AT_SPEED, cond, {"NGc": st.NGc})([st.ps3 / st.p2, st.p44 / st.p41, st.Wf])
        for heat_sink in (True, False):
            EngineTransient(eng, st, cond, J_load=0.8, heat_sink=heat_sink).step(0.05, st.Wf, st.torque)
        eng.gas_path(cond, st.NGc, st.ps3 / st.p2, st.p44 / st.p41, st.Wf, full=False)
    gas.T_from_phi(gas.phi(800.0, 0.01), 0.01)
    mix(3.0, 1100.0, 0.02, 0.2, 600.0)
    # the adaptive model's own (the sensor validation's): through a method that needs no model file
    AdaptiveModel(method="ekf").warm_up()
    # the host plant's own: the rotor's power, the sensors' readings (and the rotor's inflow errors)
    from turboshaft.control.scenario import get
    from turboshaft.plant import Plant
    from turboshaft.sensors import SensorModel

    plant = Plant(get("fig7"), SensorModel(seed=0))
    for _ in range(3):
        plant.step()
    # the change-detecting mean's (the tracking loop's filter, carrying the day)
    health_filter = make_filter(TRACKING_FILTER, 0.05, carry=1)
    for i in range(40):
        health_filter(np.array([-0.01, -0.02, 0.01, 0.0]) + 1e-4 * np.sin(i))
    print(f"engine and adaptive-model kernels compiled (or found cached) in {time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main()
