"""Trims at speed in a row, one compiled call (turboshaft.engine.chain): the same states, and the
same warm starts left behind, as the same trims called one by one — on the chord, and where the
row leaves it for trim_at_speed's own fall-backs; its errors those of trim_at_speed."""

import copy

import numpy as np
import pytest

from turboshaft.engine import chain
from turboshaft.engine.chain import RECORD_INDEX, trims_at_speed
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.health import NAMES, Health
from turboshaft.errors import EnvelopeError


def _row(eng, conds, ng, np_pct, healths):
    """The reference: trim_at_speed called once per row, in turn."""
    return np.array([[getattr(eng.trim_at_speed(c, ng, np_pct, health=Health(*h)), n) for n in RECORD_INDEX]
                     for c, h in zip(conds, healths)])


@pytest.fixture()
def warm_engine():
    """An engine whose last trim was elsewhere (a frame before), as an estimator's is."""
    eng = TurboshaftEngine()
    eng.trim_at_speed(FlightCondition(250.0, 20.0, 1.0), 94.0, 100.0, health=Health(D_com=-0.01))
    return eng


def _ekf_rows(dT=3.0):
    """The EKF's five: the health, each estimated deterioration moved by 1e-4, and the day by 0.01 K."""
    h = np.zeros((5, len(NAMES)))
    h[:, [0, 3, 4]] = (-0.012, -0.018, 0.009)
    h[1 + np.arange(3), [0, 3, 4]] += 1e-4
    c0, c1 = FlightCondition(300.0, 25.0, dT), FlightCondition(300.0, 25.0, dT + 0.01)
    return [c0, c0, c0, c0, c1], h


def test_a_row_gives_the_states_of_the_trims_one_by_one(warm_engine):
    conds, h = _ekf_rows()
    twin = copy.deepcopy(warm_engine)
    got = trims_at_speed(warm_engine, conds, 95.3, 100.0, h)
    want = _row(twin, conds, 95.3, 100.0, h)
    assert got.shape == (5, len(RECORD_INDEX))
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=0.0)
    # the next solve starts where the row left the engine, as after the last of the trims
    np.testing.assert_allclose(warm_engine.solver.last_x, twin.solver.last_x, rtol=1e-12)
    np.testing.assert_allclose(warm_engine.solver.speed_jacobian, twin.solver.speed_jacobian, rtol=1e-9)
    # and it is a solution: the differences the EKF reads are the sensitivities, not solver noise
    p3 = got[:, RECORD_INDEX["p3"]]
    assert 0.0 != p3[1] - p3[0] and abs(p3[1] - p3[0]) < 1e-3 * p3[0]


def test_a_cold_engine_and_a_row_off_the_chord_fall_back_to_trim_at_speed(monkeypatch):
    conds, h = _ekf_rows(-8.0)
    cold, twin = TurboshaftEngine(), TurboshaftEngine()
    want = _row(twin, conds, 92.0, 99.0, h)
    np.testing.assert_allclose(trims_at_speed(cold, conds, 92.0, 99.0, h), want, rtol=1e-12, atol=0.0)
    # four chord iterations allowed: from far off the row leaves the kernel at once; from the first
    # row's own solution it leaves after one solve (a step of 1e-4 takes more to 1e-9). Then
    # trim_at_speed goes on from where the kernel's last good solve left the engine.
    spied = []

    def spy(*args, _kernel=chain.chain_kernel):
        done, have_J = _kernel(*args)
        spied.append(done)
        return done, have_J

    monkeypatch.setattr(chain, "MAX_ITER", 4)
    monkeypatch.setattr(chain, "chain_kernel", spy)
    conds, h = _ekf_rows(3.0)
    conds[2] = FlightCondition(1500.0, 50.0, 20.0)
    for start in (Health(), Health(*h[0])):
        eng, ref = TurboshaftEngine(), TurboshaftEngine()
        for e in (eng, ref):
            e.trim_at_speed(conds[0], 95.3, 100.0, health=start)
        np.testing.assert_allclose(trims_at_speed(eng, conds, 95.3, 100.0, h), _row(ref, conds, 95.3, 100.0, h),
                                   rtol=1e-12, atol=0.0)
    assert spied == [0, 1]


def test_its_errors_are_trim_at_speeds():
    eng = TurboshaftEngine()
    conds, h = _ekf_rows()
    with pytest.raises(EnvelopeError, match="Ng = 20.0 % is outside"):
        trims_at_speed(eng, conds, 20.0, 100.0, h)
    with pytest.raises(ValueError, match="one row of 6 health values per condition"):
        trims_at_speed(eng, conds, 95.0, 100.0, h[:3])
    bad = h.copy()
    bad[2, 0] = np.nan
    with pytest.raises(ValueError, match="finite and within"):
        trims_at_speed(eng, conds, 95.0, 100.0, bad)
    assert trims_at_speed(eng, [], 95.0, 100.0, np.zeros((0, 6))).shape == (0, len(RECORD_INDEX))
