"""The day's filter (turboshaft.estimation.day): a steady day held as the change-detecting mean
holds it, a moving day followed without a mean's lag, and no single reading moving it far."""

import math

import numpy as np
import pytest

from turboshaft.errors import EstimatorError
from turboshaft.estimation.day import DayFilter
from turboshaft.estimation.filters import ChangeDetectingMean, make_filter

DT = 0.05
SIGMA = 0.5   # K: about the per-frame scatter of the day a tracking gain reads


def readings(day, seed=0):
    return np.asarray(day, float) + np.random.default_rng(seed).normal(0.0, SIGMA, len(day))


def run(f, z):
    return np.array([f(np.array([v]))[0] for v in z])


def test_a_steady_day_is_the_change_detecting_mean():
    """No alarm on a steady day: the level is the same mean (and sd) as the change-detecting
    mean of the same memory, frame by frame (an independent implementation of the same average)."""
    z = readings(np.full(4000, 3.0), seed=1)
    day, cdm = DayFilter(DT, h=12.0, memory=300.0, clip=3.0), ChangeDetectingMean(DT, h=12.0, memory=300.0, clip=3.0)
    a, b = run(day, z), run(cdm, z)
    assert day.alarms == 0 and cdm.alarms == 0
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)
    np.testing.assert_allclose(day.sd(), cdm.sd(), rtol=1e-9)
    assert abs(a[-1] - 3.0) < 4 * SIGMA / math.sqrt(len(z))
    assert not day.moving and day.moved == 0.0


def test_a_ramp_is_followed_without_the_lag_of_a_mean():
    """15 K in 60 s (0.25 K/s) after 40 s steady: during the ramp the level stays within 0.3 K of
    the day (0.22-0.31 K over five seeds; a mean since its last restart lags by half the ramp since then: 0.9-1.3 K), and after it,
    settled, within 0.05 K; what moved it is the day's change (``moved``), not a refinement."""
    t = np.arange(0, 160, DT)
    truth = np.clip((t - 40.0) / 60.0, 0.0, 1.0) * 15.0
    f = DayFilter(DT, h=12.0, memory=300.0, clip=3.0)
    moved = []
    level = []
    for v in readings(truth, seed=2):
        level.append(f(np.array([v]))[0])
        moved.append(f.moved)
    level, moved = np.array(level), np.array(moved)
    ramp = (t > 45.0) & (t < 100.0)
    assert np.abs(level - truth)[ramp].max() < 0.4
    assert np.abs(level - truth)[t > 140.0].max() < 0.05
    assert f.alarms >= 1 and not f.moving
    # the whole change came through ``moved`` (while moving), within a kelvin
    assert abs(moved.sum() - 15.0) < 1.0
    # the same ramp through the change-detecting mean: far behind
    cdm = run(ChangeDetectingMean(DT, h=12.0, memory=300.0, clip=3.0), readings(truth, seed=2))
    assert np.abs(cdm - truth)[ramp].max() > 2 * np.abs(level - truth)[ramp].max()


def test_one_wild_reading_barely_moves_the_day():
    """A 20 K reading, steady or in the middle of a ramp: the level moves by at most the clipped
    innovation through the gain (steady: 1/n of it; moving: clip x K x sd), never by 20 K."""
    t = np.arange(0, 100, DT)
    for truth in (np.zeros_like(t), np.clip((t - 20.0) / 60.0, 0.0, 1.0) * 15.0):
        z = readings(truth, seed=3)
        clean = run(DayFilter(DT), z)
        z[1500] += 20.0
        spiked = run(DayFilter(DT), z)
        assert np.abs(spiked - clean).max() < 0.15     # measured: 0.013 steady, 0.04-0.05 moving


def test_a_shift_moves_the_level_and_the_filter_goes_on_from_it():
    """A day moved by 2 K where the filter did not read it (T2 through a manoeuvre): the level
    moves by 2 K at once, and readings about the new level after it neither alarm nor move it
    back (the sums forgotten); the same readings without the shift pull the mean slowly."""
    t = np.arange(0, 40, DT)
    z = readings(np.where(t < 20.0, 0.0, 2.0), seed=4)
    f = DayFilter(DT, h=12.0, memory=300.0, clip=3.0)
    for v in z[t < 20.0]:
        f(np.array([v]))
    before = float(f.y[0])
    f.shift(2.0)
    assert float(f.y[0]) == pytest.approx(before + 2.0, abs=1e-12)
    alarms = f.alarms
    after = run(f, z[t >= 20.0])
    assert f.alarms == alarms and not f.moving
    assert abs(after[-1] - 2.0) < 0.2


def test_the_spec_and_its_errors():
    f = make_filter("day:8:60", DT)
    assert isinstance(f, DayFilter) and f.h == 8.0 and f.n_max == 1200
    with pytest.raises(EstimatorError, match="at most"):
        make_filter("day:1:2:3:4:5:6:7", DT)
    with pytest.raises(EstimatorError, match="clip"):
        make_filter("day:8:60:0.2", DT)
    with pytest.raises(EstimatorError, match="memory"):
        make_filter("day:8:-1", DT)


def test_state_is_taken_back():
    f = DayFilter(DT)
    z = readings(np.r_[np.zeros(400), np.linspace(0, 5, 400)], seed=4)
    run(f, z[:600])
    saved = f.state()
    after = run(f, z[600:])
    f.restore(saved)
    np.testing.assert_array_equal(run(f, z[600:]), after)


def test_a_drift_goes_on_through_a_hold():
    """The health filter's line (``trend``) through frames it cannot learn from (a manoeuvre):
    ``skip`` lets time pass, so after 40 s held the output is the drift's level now — within 1e-3
    of the true line (the line's slope, known to some 5e-6 /s from 30 s of frames, carried 40 s:
    measured 2.7e-4), where the held mean stands still 40 s behind (the drift's 4e-3)."""
    rate = -1e-4                    # per second: 0.02 in 200 s
    t = np.arange(0, 120, DT)
    rng = np.random.default_rng(5)
    f = make_filter("cusum:12:30:3:onset,trend,revert", DT)
    for ti in t:
        f(np.array([rate * ti + rng.normal(0.0, 2e-3)]))
    assert f.trending[0]
    held = 0
    while held < round(40.0 / DT):
        out = f.skip()
        held += 1
    assert abs(out[0] - rate * (t[-1] + 40.0)) < 1e-3
    frozen = make_filter("cusum:12:30:3:onset,trend,revert", DT)
    rng = np.random.default_rng(5)
    for ti in t:
        y = frozen(np.array([rate * ti + rng.normal(0.0, 2e-3)]))
    assert abs(y[0] - rate * (t[-1] + 40.0)) > 3.5e-3


def _gaps(values, rng_seed=0, sd=0.1):
    from turboshaft.estimation.day import AirOrEngine

    w = AirOrEngine(look_back=200, before=200, z=4.0)
    for v in np.asarray(values, float) + np.random.default_rng(rng_seed).normal(0.0, sd, len(values)):
        w.push(v)
    return w


def test_a_gap_that_stands_is_the_air_and_one_that_moves_the_engine():
    """The gap between a gain's day and T2's reading: constant (the air moved both, or nothing
    moved) -> the air, whatever the window; a step of 0.2 K in its last frames (0.1 K of scatter)
    -> the engine, found within a window that also holds frames from before the step."""
    steady = np.zeros(400)
    for seed in range(20):
        assert not _gaps(steady, seed).engine(31)
    stepped = np.r_[np.zeros(394), np.full(6, 0.3)]
    assert all(_gaps(stepped, seed).engine(31) for seed in range(20))
    # the same step in a scatter of 1 K (T2's in the contract): not told from the air
    assert not any(_gaps(stepped, seed, sd=1.0).engine(31) for seed in range(20))


def test_the_gap_says_nothing_without_enough_frames_before_and_skips_missing_readings():
    from turboshaft.estimation.day import AirOrEngine

    w = AirOrEngine(look_back=200, before=200, min_before=40)
    for v in np.r_[np.zeros(30), np.full(5, 1.0)]:
        w.push(v)
    assert not w.engine(5)                       # 30 frames before: too few to judge by
    w = _gaps(np.r_[np.zeros(394), np.full(6, 0.3)])
    state = w.state()
    w.push(math.nan)                             # a frame without T2: counted as nothing
    assert w.engine(31)
    w.restore(state)
    assert w.state()[1] == state[1]
    with pytest.raises(ValueError):
        AirOrEngine(look_back=0, before=10)


def test_a_gap_that_got_noisier_is_no_change_of_the_engine():
    """The gap's scatter five times larger in its last 31 frames, its mean unchanged (a sensor
    the gain reads became noisy): its recent mean leaves the old one by many of the old standard
    errors, but that is noise, not a step: the air's (rule 1 holds the health), not the engine's.
    The same frames with the old scatter and a step are the engine's."""
    from turboshaft.estimation.day import AirOrEngine

    flagged = {"noisier": 0, "stepped": 0}
    for seed in range(20):
        rng = np.random.default_rng(seed)
        for case, recent in (("noisier", rng.normal(0.0, 0.5, 31)), ("stepped", 0.3 + rng.normal(0.0, 0.1, 31))):
            w = AirOrEngine(look_back=200, before=200)
            for v in np.r_[rng.normal(0.0, 0.1, 369), recent]:
                w.push(v)
            flagged[case] += w.engine(31)
    assert flagged == {"noisier": 0, "stepped": 20}


def test_with_precise_readings_a_model_s_hundredths_of_a_kelvin_are_no_move_of_the_day():
    """Readings of 0.005 K of scatter (sensors far better than the contract's): a 0.02 K offset for
    2 s (what a model a trim's tolerance off reads) is not found moving — the detector standardizes
    by at least DETECT_SD_FLOOR — while a 0.3 K step (a front's second) is, within a second. At the
    readings' own scatter the offset raised an alarm (the unfloored detector, measured: 4
    frames after it began)."""
    rng = np.random.default_rng(4)
    base = np.full(1200, 2.0) + rng.normal(0.0, 0.005, 1200)
    offset = base.copy()
    offset[800:840] += 0.02
    f = DayFilter(DT, h=12.0, memory=300.0, clip=3.0)
    run(f, offset)
    assert f.alarms == 0 and not f.moving
    step = base.copy()
    step[800:] += 0.3
    f = DayFilter(DT, h=12.0, memory=300.0, clip=3.0)
    levels = run(f, step)
    assert f.alarms >= 1
    assert abs(levels[820] - 2.3) < 0.05           # followed within a second
