"""One interface for every estimator: names matched, registry, filter."""

import numpy as np
import pytest

from turboshaft.estimation import ESTIMATED, METHODS, EstimatorError, LearnedEstimator, LowPassFilter, create
from turboshaft.estimation.filters import make_filter
from turboshaft.learning import MRRLSSVR
from turboshaft.signals import CHANNELS


def _model(inputs, outputs):
    rng = np.random.default_rng(0)
    X = rng.uniform(size=(80, len(inputs)))
    Y = np.column_stack([X[:, 0] - X[:, 1], X[:, 2] * 0.5, X[:, 3] ** 2])
    return X, Y, MRRLSSVR(Q=40, gamma=1e3, v=0.8).fit(X, Y, input_names=list(inputs), output_names=list(outputs))


def test_columns_are_matched_by_name_not_position():
    """A model trained with inputs and outputs in another order gives the same answer through
    the interface as one trained in the contract's order."""
    X, Y, straight = _model(CHANNELS, ESTIMATED)
    perm_in = list(np.random.default_rng(3).permutation(len(CHANNELS)))
    perm_out = [2, 0, 1]
    _, _, permuted = _model([CHANNELS[i] for i in perm_in], [ESTIMATED[j] for j in perm_out])
    permuted.fit(X[:, perm_in], Y[:, perm_out], input_names=[CHANNELS[i] for i in perm_in],
                 output_names=[ESTIMATED[j] for j in perm_out])
    a, b = LearnedEstimator(straight), LearnedEstimator(permuted)
    for x in X[:5]:
        np.testing.assert_allclose(b.estimate(x), a.estimate(x), rtol=1e-6, atol=1e-8)


def test_a_model_on_a_subset_of_the_channels_uses_those_by_name():
    """A model trained before a channel was added still works: it reads the channels it knows."""
    X, Y, full = _model(CHANNELS, ESTIMATED)
    keep = [0, 1, 2, 3, 5, 6]
    _, _, sub = _model([CHANNELS[i] for i in keep], ESTIMATED)
    sub.fit(X[:, keep], Y, input_names=[CHANNELS[i] for i in keep], output_names=list(ESTIMATED))
    est = LearnedEstimator(sub)
    for x in X[:5]:
        np.testing.assert_allclose(est.estimate(x), sub.predict(x[keep]), rtol=1e-12)
    assert est.in_envelope(X[0])


def test_a_model_with_other_channels_or_outputs_is_refused():
    _, _, m = _model([*CHANNELS[:-1], "T9"], ESTIMATED)
    with pytest.raises(EstimatorError, match="unknown: \\['T9'\\]"):
        LearnedEstimator(m)
    _, _, m = _model(CHANNELS, ("D_com", "D_gas", "D_com_eff"))
    with pytest.raises(EstimatorError, match="lack \\['D_pow'\\]"):
        LearnedEstimator(m)


def test_registry_builds_the_shipped_and_model_based_methods():
    assert set(METHODS) == {"mrr", "mrr-level", "mrr-paper", "rr", "lssvr", "bpnn", "ekf"}
    for name in ("mrr", "mrr-level", "mrr-paper", "ekf"):
        est = create(name)
        assert est.name == name and est.outputs == ESTIMATED
    with pytest.raises(EstimatorError, match="needs its trained model file"):
        create("rr")
    with pytest.raises(EstimatorError, match="unknown estimation method 'svm'"):
        create("svm")


def test_low_pass_filter_is_the_discrete_first_order_lag():
    f = LowPassFilter(tau=1.0, dt=0.05)
    assert f(np.array([1.0]))[0] == 1.0                 # starts at its first value
    y = [f(np.array([0.0]))[0] for _ in range(20)]      # one time constant of frames
    assert y[-1] == pytest.approx((1 / 1.05) ** 20)      # (tau / (tau + dt))^n
    assert y[-1] == pytest.approx(np.exp(-1.0), rel=0.03)
    f.reset()
    assert f(np.array([5.0]))[0] == 5.0
    assert LowPassFilter(0.0)(np.array([3.0]))[0] == 3.0
    with pytest.raises(ValueError):
        LowPassFilter(-1.0)


def test_change_detecting_mean_averages_since_the_last_change():
    """White noise around a piecewise-constant level: no alarm in 2000 steady frames, an alarm
    within a few frames of a 4-sigma step, and then the plain mean of the frames since it."""
    from turboshaft.estimation.filters import ChangeDetectingMean

    rng = np.random.default_rng(3)
    sd = np.array([0.001, 0.003])
    f = ChangeDetectingMean(dt=0.05)
    for _ in range(2000):
        y = f(rng.normal(0.0, sd))
    assert f.alarms == 0
    assert np.all(np.abs(y) < 3 * sd / np.sqrt(600))          # the memory is 30 s = 600 frames
    level = np.array([-0.01, 0.012])                            # 10 and 4 standard deviations
    frames = [rng.normal(level, sd) for _ in range(400)]
    first_alarm = None
    for i, x in enumerate(frames):
        y = f(x)
        if first_alarm is None and f.alarms:
            first_alarm = i
    assert first_alarm is not None and first_alarm <= 5
    assert f.alarms == 1                                        # one change, one alarm
    np.testing.assert_allclose(y, np.mean(frames[first_alarm:], axis=0), rtol=1e-9)
    assert np.all(np.abs(y - level) < 4 * sd / np.sqrt(400 - first_alarm))
    assert np.sqrt(f.var) == pytest.approx(sd, rel=0.3)        # the scatter it learned


def test_filter_specs():
    from turboshaft.estimation.filters import ChangeDetectingMean, make_filter

    assert isinstance(make_filter("cusum"), ChangeDetectingMean) and make_filter("cusum:12").h == 12.0
    assert make_filter("lowpass:2").tau == 2.0 and make_filter(0.5).tau == 0.5 and make_filter("none").tau == 0.0
    for bad in ("kalman", "lowpass:x", "lowpass:-1", "cusum:0"):
        with pytest.raises(EstimatorError):
            make_filter(bad)


def test_a_clipped_cusum_ignores_one_wild_frame_but_follows_a_step():
    """cusum:H:MEMORY:CLIP: one frame 50 standard deviations off restarted the plain detector's
    mean at that frame (the day read from T2 jumped 2.8 K on one reading); clipped at 3, an
    alarm needs at least two frames and at most ceil(8 / 2.5) = 4, and a real step takes no more."""
    rng = np.random.default_rng(1)
    for spec, restarted in (("cusum", True), ("cusum:8:30:3", False)):
        f = make_filter(spec)
        for x in rng.normal(0.0, 1.0, 400):
            f(np.array([x]))
        before = f.alarms
        y = f(np.array([50.0]))[0]
        assert (f.alarms > before) == restarted and (y == 50.0) == restarted, spec
    f = make_filter("cusum:8:30:3")
    for x in rng.normal(0.0, 1.0, 400):
        f(np.array([x]))
    frames = next(i for i, x in enumerate(rng.normal(10.0, 1.0, 20), 1) if f(np.array([x]))[0] > 5.0)
    assert 2 <= frames <= 4          # 4 from a statistic at 0; fewer where noise had raised it
    with pytest.raises(EstimatorError, match="bad filter spec"):
        make_filter("cusum:8:30:0.2")


def test_an_onset_restart_starts_the_mean_where_the_change_began():
    """cusum:H:MEMORY::onset: the mean after an alarm is that of the frames since the alarming
    sum last stood at zero (Page's onset), not the last frame alone as the plain detector's."""
    rng = np.random.default_rng(2)
    plain, onset = make_filter("cusum"), make_filter("cusum:8:30::onset")
    fed = list(rng.normal(0.0, 1.0, 400))
    for x in fed:
        plain(np.array([x, -x]))
        onset(np.array([x, -x]))
    for x in rng.normal(3.0, 1.0, 12):
        fed.append(x)
        a, b = plain(np.array([x, -x])), onset(np.array([x, -x]))
        if onset.alarms:
            break
    assert onset.alarms == 1 and plain.alarms == 1 and a[0] == fed[-1]     # the plain one: the last frame
    assert onset.n >= 2 and b[0] == pytest.approx(np.mean(fed[-onset.n:])) and b[1] == pytest.approx(-b[0])
    with pytest.raises(EstimatorError, match="bad filter spec"):
        make_filter("cusum:8:30:4:later")


def test_a_burst_of_bad_frames_is_undone_and_a_real_change_kept():
    """``revert`` (issue 33): five frames far off restart the mean at them; when the frames come
    back, a second alarm within 2 s finds the level back where it was, and the state from before
    the burst is taken back — as if the burst had not been. A real step, which stays, is kept;
    and without ``revert`` the burst leaves the mean on the few frames after it."""
    rng = np.random.default_rng(7)
    noise = rng.normal(0.0, 1.0, (700, 2))
    spec = "cusum:12:30:3:onset,trend"
    with_burst, clean, plain = make_filter(spec + ",revert"), make_filter(spec + ",revert"), make_filter(spec)
    for i, x in enumerate(noise[:425]):       # to 20 frames after the burst
        bad = x + (40.0 if 400 <= i < 405 else 0.0)
        a, b, c = with_burst(bad), clean(x), plain(bad)
    assert with_burst.reverts == 1 and with_burst.alarms == 2
    assert np.abs(a - b).max() < 0.02 and np.abs(c - b).max() > 0.2     # the plain filter: on few frames
    step = make_filter(spec + ",revert")
    for i, x in enumerate(noise):
        y = step(x + (5.0 if i >= 400 else 0.0))
    assert step.reverts == 0 and step.alarms >= 1 and np.abs(y - 5.0).max() < 0.3
    with pytest.raises(EstimatorError, match="revert needs onset"):
        make_filter("cusum:12:30:3:revert")


def test_a_state_taken_back_replays_the_same_frames_the_same_way():
    """What the look-back of a manoeuvre relies on (QuasiSteady.guard): a filter restored to a
    kept state answers the same frames as it did the first time — an onset restart included,
    whose sums were once updated in place and so not taken back."""
    rng = np.random.default_rng(4)
    f = make_filter("cusum:12:30:3:onset,trend", carry=1)
    for x in rng.normal(0.0, 1.0, (300, 3)):
        f(x)
    kept = f.state()
    step = rng.normal(0.0, 1.0, (60, 3)) + [4.0, 0.0, 0.0]
    first = [np.array(f(x), float) for x in step]
    alarms = f.alarms
    f.restore(kept)
    again = [np.array(f(x), float) for x in step]
    assert alarms >= 1 and f.alarms == alarms
    np.testing.assert_array_equal(np.array(again), np.array(first))


def test_a_trend_is_followed_without_lag_and_a_constant_is_still_a_mean():
    """cusum:...:trend: on a ramp of 0.02 in 600 s (issue 20's drift) under white noise of
    1.4e-3 a frame, the plain mean lags by about the ramp's change in its 30 s memory and its
    alarms restart it from few frames (worst error from 60 s on near 1e-3); the line follows
    it within 3e-4 (the plain one 9.6e-4 worst, measured). On a constant the slope test keeps out of the way: the output is the mean
    (errors as small as without the line)."""
    t = np.arange(12000) * 0.05
    late = t >= 60.0
    for truth, bar_plain, bar_trend in ((-0.02 * t / 600.0, 8e-4, 3e-4), (np.full(len(t), -0.01), None, 2e-4)):
        worst = {}
        for spec in ("cusum:12:30:3:onset", "cusum:12:30:3:onset,trend"):
            rng = np.random.default_rng(3)
            f = make_filter(spec)
            out = np.array([f(np.array([v + 1.4e-3 * rng.standard_normal()]))[0] for v in truth])
            worst[spec] = np.abs(out[late] - truth[late]).max()
        if bar_plain is not None:
            assert worst["cusum:12:30:3:onset"] > bar_plain, worst
        assert worst["cusum:12:30:3:onset,trend"] < bar_trend, worst
    f = make_filter("cusum:8:30::trend,onset")
    assert f.trend and f.onset
    with pytest.raises(EstimatorError, match="bad filter spec"):
        make_filter("cusum:8:30::trend,later")


def test_a_carried_component_is_averaged_as_the_outputs_are_and_never_judged():
    """cusum ``carry``: the judged outputs are what they are without the carried component (the
    same filter without it, bit for bit); the carried component, which here steps by 100 of the
    outputs' scatter, raises no alarm; ``carried`` is its mean since the start (numpy's) where the
    output is a mean, and the level of the same weighted line (numpy's polyfit, weights lam^age)
    where the output trends."""
    from turboshaft.estimation.filters import ChangeDetectingMean

    rng = np.random.default_rng(5)
    n = 500                                               # within the 30 s memory: a plain mean
    judged = rng.normal(0.0, 1e-3, (n, 2))
    carried = np.where(np.arange(n) < 250, 0.0, 0.1) + rng.normal(0.0, 1e-4, n)
    plain, with_carry = ChangeDetectingMean(h=12, clip=3), ChangeDetectingMean(h=12, clip=3, carry=1)
    for j, c in zip(judged, carried):
        a, b = plain(j), with_carry(np.r_[j, c])
        np.testing.assert_array_equal(a, b[:2])
    assert with_carry.alarms == 0
    np.testing.assert_allclose(with_carry.carried[:, 0], np.mean(carried), rtol=1e-12)
    # a slow ramp in the first output: it trends, the second does not (800 frames: beyond the
    # memory, exponential weights; the line starts after the 20 frames that seed the scatter)
    rng = np.random.default_rng(1)
    n = 800
    k = np.arange(n)
    ramp = np.column_stack([-1.5e-6 * k, np.zeros(n)]) + rng.normal(0.0, 1e-3, (n, 2))
    day = 0.3 / np.sqrt(1.0 + k) + rng.normal(0.0, 1e-3, n)     # a day estimate that converges
    f = ChangeDetectingMean(h=12, clip=3, trend=True, carry=1)
    for j, c in zip(ramp, day):
        f(np.r_[j, c])
    assert f.alarms == 0 and f.trending.tolist() == [True, False]
    age = (n - 1 - k)[20:]
    level = np.polyfit(-age, day[20:], 1, w=np.sqrt(f.lam ** age))[1]    # the line's value now (age 0)
    assert f.carried[0, 0] == pytest.approx(level, rel=1e-9)
    mean = day[0]
    for i in range(1, n):                                       # the mean, its memory f.n_max frames
        mean += (day[i] - mean) / min(i + 1, f.n_max)
    assert f.carried[1, 0] == pytest.approx(mean, rel=1e-9)


def test_a_model_file_of_another_estimator_is_not_run_under_the_method_s_name(tmp_path):
    """Issue 33 (5): an RR-LSSVR file ran as (and was labelled) bpnn, the tracking gain's file
    as rr. The file's class is checked against the method's; within MRR-LSSVR a gain and a
    level-line map still stand in for each other (registry.defaults_for)."""
    from turboshaft.errors import ModelFileError
    from turboshaft.estimation.registry import shipped_model_path
    from turboshaft.learning import RRLSSVR

    X = np.random.default_rng(0).uniform(size=(40, len(CHANNELS)))
    rr = RRLSSVR(Q=5).fit(X, X[:, :3] * 0.01, input_names=list(CHANNELS), output_names=list(ESTIMATED))
    path = rr.save(tmp_path / "rr.npz")
    with pytest.raises(ModelFileError, match="holds a RRLSSVR, expected a BPNN"):
        create("bpnn", path)
    assert type(create("rr", path).model).__name__ == "RRLSSVR"
    with pytest.raises(ModelFileError, match="holds a MRRLSSVR, expected a RRLSSVR"):
        create("rr", shipped_model_path("mrr"))
    assert create("mrr-level", shipped_model_path("mrr")).name == "mrr-level"
