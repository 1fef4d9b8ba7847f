"""The compiled core (turboshaft.jit): the same source run as Python (NUMBA_DISABLE_JIT=1) gives
the compiled numbers, and the engine's tests pass that way too; a kernel's status becomes the
typed, explained error."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.dynamics import EngineTransient
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import Health
from turboshaft.errors import EnvelopeError
from turboshaft.jit import COMPILED

ROOT = Path(__file__).resolve().parents[2]

#: trims, tracking trims, fuel steps and a transient with the heat sink, both gas models: the
#: figures a caller reads, as JSON
FIGURES = """
import json
import numpy as np
from turboshaft.engine.chain import trims_at_speed
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.dynamics import EngineTransient
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import Health
from turboshaft.jit import COMPILED
out = {"compiled": COMPILED, "rows": []}
rng = np.random.default_rng(7)
for gas in ("report", "real"):
    eng = TurboshaftEngine(gas=gas)
    for _ in range(4):
        cond = FlightCondition(rng.uniform(0, 1500), rng.uniform(0, 60), rng.uniform(-20, 20))
        hl = Health(*rng.uniform(-0.02, 0.02, 6))
        s = eng.trim(cond, power=rng.uniform(300e3, 650e3), health=hl)
        t = eng.trim_at_speed(cond, s.Ng + 0.5, 101.0, health=hl, gg_accel=0.3)
        f = eng.along_fuel(cond, t, 0.01, health=hl)
        out["rows"] += [[s.Ng, s.p3, s.T45, s.SMC, s.Wf, s.T46], [t.p3, t.T45, t.Wf, t.power, t.SMC],
                        [f.p3, f.p44, f.T45, f.power]]
        rows = np.array([hl.values] * 3) + np.diag([1e-3] * 3 + [0.0] * 3)[:3]
        out["rows"] += trims_at_speed(eng, [cond] * 3, s.Ng, 100.0, rows).tolist()
    tr = EngineTransient(eng, s, cond, J_load=0.8, health=hl)
    for i in range(40):
        st = tr.step(0.05, s.Wf * (1 + 0.1 * np.sin(i / 5)), s.torque)
        out["rows"].append([st.Ng, st.Np, st.T41, st.T45, st.power])
# the rotor's power (the plant's load) and the host's sensor readings, compiled too
from turboshaft.helicopter.rotor import required_power
from turboshaft.sensors import SensorModel
from turboshaft.signals import measured
for H, V, climb in ((0.0, 0.0, 0.0), (300.0, 25.0, 2.5), (900.0, 50.0, -3.0)):
    p = required_power(H, V, climb, omega=rng.uniform(26.0, 28.0), delta_T=rng.uniform(-15, 15))
    out["rows"].append([p.total, p.induced, p.profile, p.tail, p.induced_velocity, p.main_rotor_torque])
sensors = SensorModel(seed=3, bias={"T45": 2.0})
for _ in range(3):
    out["rows"].append(sensors.measure(measured(st)).as_array().tolist())
print(json.dumps(out))
"""


def _figures(disable_jit: bool) -> dict:
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1" if disable_jit else "0"}
    done = subprocess.run([sys.executable, "-c", FIGURES], env=env, capture_output=True, text=True, timeout=600,
                          cwd=ROOT)
    assert done.returncode == 0, done.stderr[-2000:]
    return json.loads(done.stdout)


@pytest.mark.slow
def test_the_interpreted_source_gives_the_compiled_numbers():
    compiled, interpreted = _figures(False), _figures(True)
    assert compiled["compiled"] and not interpreted["compiled"]
    for a, b in zip(compiled["rows"], interpreted["rows"], strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=0.0)


@pytest.mark.slow
def test_the_engine_tests_pass_interpreted():
    # the engine's and the rotor's (the plant's load is a kernel too)
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "tests/engine",
                           "tests/helicopter", "--deselect", "tests/engine/test_compiled.py"], env=env,
                          capture_output=True, text=True,
                          timeout=1800, cwd=ROOT)
    assert done.returncode == 0, done.stdout[-3000:]
    assert " passed" in done.stdout


def test_a_kernel_status_is_a_typed_explained_error():
    eng = TurboshaftEngine()
    cond = FlightCondition(300.0, 25.0)
    s = eng.trim(cond, power=400e3)
    with pytest.raises(EnvelopeError, match="unphysical trial point"):
        eng.gas_path(cond, s.NGc, 0.9, 0.25, s.Wf, full=False)
    with pytest.raises(EnvelopeError, match="fuel-air ratio"):
        eng.front(cond, s.NGc, s.ps3 / s.p2, 10.0)
    with pytest.raises(EnvelopeError, match="no forward flow"):
        eng.maps.pt_flow(1.01)
    f = eng.front(cond, s.NGc, s.ps3 / s.p2, s.Wf)
    assert f.r_gg_flow == pytest.approx(0.0, abs=1e-8)      # the trim's own pass: in balance
    assert COMPILED == (os.environ.get("NUMBA_DISABLE_JIT", "0") in ("", "0"))


def test_the_transient_reports_a_gas_path_that_does_not_converge():
    eng = TurboshaftEngine()
    cond = FlightCondition(0.0, 0.0)
    s = eng.trim(cond, power=500e3)
    tr = EngineTransient(eng, s, cond, health=Health())
    with pytest.raises((EnvelopeError, RuntimeError)):
        tr.step(0.05, 5.0, s.torque)           # fifty times the fuel: no gas path


def test_every_kernel_is_under_the_sources_its_cache_is_keyed_by():
    """The cache's key hashes jit.py, engine/ and thermo/: a kernel elsewhere would not be
    recompiled when a callee changes."""
    import ast

    from turboshaft.jit import CORE_SOURCES, PACKAGE

    covered = set()
    for name in CORE_SOURCES:
        p = PACKAGE / name
        covered |= {p} if p.is_file() else set(p.glob("*.py"))
    outside = []
    for f in PACKAGE.rglob("*.py"):
        tree = ast.parse(f.read_text(encoding="utf-8"))
        kernels = [n.name for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)
                   and any(isinstance(d, ast.Name) and d.id == "kernel" for d in n.decorator_list)]
        if kernels and f not in covered:
            outside.append((str(f.relative_to(PACKAGE)), kernels))
    assert outside == []
    assert covered and len(covered) > 20


def test_the_cache_is_keyed_by_the_sources():
    from turboshaft.engine.pass_kernels import gas_path_kernel
    from turboshaft.jit import SOURCES, CoreCacheLocator, cache_root

    loc = CoreCacheLocator.from_function(gas_path_kernel.py_func, gas_path_kernel.py_func.__code__.co_filename)
    assert loc is not None and loc.get_source_stamp() == SOURCES
    assert Path(loc.get_cache_path()) == cache_root() / SOURCES / "engine"
    assert CoreCacheLocator.from_function(json.dumps, json.__file__) is None     # not ours: Numba's own
