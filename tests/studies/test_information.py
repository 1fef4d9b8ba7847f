"""The window bound with the day read from T2 (turboshaft.studies.information.window_bound),
against a direct solve of the same estimation problem written out frame by frame, and against
the per-frame bound where the day is known."""

import numpy as np
import pytest

from turboshaft.signals import DEFAULT_NOISE, GAS_CHANNELS, RESIDUAL_CHANNELS
from turboshaft.studies import information as inf

H, VX, HEALTH = 400.0, 30.0, {"D_com": -0.01, "D_gas": -0.02, "D_pow": 0.01}


@pytest.fixture(scope="module")
def point():
    from turboshaft.engine.health import Health
    from turboshaft.plant import coupled_trim

    st, _ = coupled_trim(H, VX, Health(**HEALTH))
    return st, inf.gas_path_jacobian(H, VX, 0.0, st.Ng, st.Np, HEALTH)


def _stacked_covariance(jac, n_frames: int, n_shared: int, health_terms, drop=()) -> np.ndarray:
    """One weighted least squares over every frame: ``n_shared`` unknowns shared by the frames
    (the last of them the day) and each frame's own Ng, Np, H, Vx, these measured directly
    besides the gas path and T2; ``health_terms(f)``: frame f's health as (first column, coefficient)
    pairs over the shared unknowns; ``drop``: shared columns not in the problem. The covariance
    of its solution, inverted whole."""
    z0, J = jac
    m = len(RESIDUAL_CHANNELS)
    values = np.exp(z0[:m])
    sd_z = [DEFAULT_NOISE[c] if c in ("p3", "p44") else DEFAULT_NOISE[c] / v for c, v in zip(RESIDUAL_CHANNELS, values)]
    sd_z.append(DEFAULT_NOISE["T2"])
    n_par = n_shared + 4 * n_frames
    rows, sig = [], []
    for f in range(n_frames):
        own = n_shared + 4 * f
        for i in range(m + 1):
            r = np.zeros(n_par)
            for col, coeff in health_terms(f):
                r[col:col + 3] = coeff * J[i, :3]
            r[n_shared - 1] = J[i, 3]
            r[own:own + 4] = J[i, 4:]
            rows.append(r)
            sig.append(sd_z[i])
        for j, c in enumerate(("Ng", "Np", "H", "Vx")):
            r = np.zeros(n_par)
            r[own + j] = 1.0
            rows.append(r)
            sig.append(DEFAULT_NOISE[c])
    A, w = np.delete(np.array(rows), list(drop), axis=1), 1.0 / np.array(sig)
    return np.linalg.inv((A * w[:, None] ** 2).T @ A)


def _stacked_bound(jac, n_h: int, n_o: int) -> tuple[np.ndarray, float]:
    """The window bound's problem frame by frame: the window's health (columns 0-2), the other
    frames' health (3-5), the day (6)."""
    C = _stacked_covariance(jac, n_h + n_o, 7, lambda f: [(0 if f < n_h else 3, 1.0)],
                            drop=() if n_o else range(3, 6))
    day = 6 if n_o else 3
    return np.sqrt(np.diag(C)[:3]), float(np.sqrt(C[day, day]))


@pytest.mark.parametrize("n_h, n_o", [(3, 2), (4, 0)])
def test_the_window_bound_is_the_direct_solve_of_every_frame(point, n_h, n_o):
    st, jac = point
    sd, day = inf.window_bound(H, VX, HEALTH, n_h, n_h + n_o, Ng=st.Ng, Np=st.Np, jacobian=jac)
    sd_ref, day_ref = _stacked_bound(jac, n_h, n_o)
    assert sd == pytest.approx(sd_ref, rel=1e-6) and day == pytest.approx(day_ref, rel=1e-6)


def _stacked_drift_bound(jac, n: int, n_o: int, window: tuple[int, int]) -> np.ndarray:
    """A drift frame by frame: frame k of the drift has the health D0 + r k (D0 columns 0-2, r
    3-5), the n_o frames before it another unknown health (6-8), the day (9); the window mean's
    standard deviation from the whole inverse."""
    def terms(f):
        k = f - n_o                                   # the drift's frame count (negative: before it)
        return [(0, 1.0), (3, float(k))] if k >= 0 else [(6, 1.0)]

    C = _stacked_covariance(jac, n + n_o, 10, terms, drop=() if n_o else range(6, 9))
    c = np.zeros((3, len(C)))
    c[:, 0:3], c[:, 3:6] = np.eye(3), 0.5 * sum(window) * np.eye(3)
    return np.sqrt(np.diag(c @ C @ c.T))


@pytest.mark.parametrize("n, n_o, window", [(6, 0, (3, 5)), (5, 3, (0, 4)), (7, 2, (6, 6))])
def test_the_drift_bound_is_the_direct_solve_of_every_frame(point, n, n_o, window):
    """A drifting health's floor (issue 20's slow_drift had none): the window mean of a health
    that moves along a line, against the same problem solved whole."""
    _, jac = point
    M = inf.frame_information(H, VX, jac)
    sd = inf.drift_bound(M, n, window, before_frames=n_o)
    assert sd == pytest.approx(_stacked_drift_bound(jac, n, n_o, window), rel=1e-6)
    with pytest.raises(ValueError, match="within the 4 drift frames"):
        inf.drift_bound(M, 4, (2, 4))


def test_a_drift_is_found_where_it_starts():
    t = np.arange(40)
    D = np.zeros((40, 3))
    D[10:30] = np.outer(t[10:30] - 10, [-1e-4, -5e-5, 0.0])
    D[30:] = D[29]
    assert inf.drift_start(D, 25) == 10 and inf.drift_start(D, 29) == 10
    assert inf.drift_start(D, 35) is None and inf.drift_start(D, 5) is None


def test_with_the_day_known_it_is_the_per_frame_bound_over_the_frames(point):
    """The paper's gas path, T2 (nearly) exact and every frame with the window's health: the
    per-frame Cramér-Rao bound of :func:`information_bound` (its own linearization, at the coupled
    trim) over sqrt(n)."""
    st, _ = point
    paper4 = inf.gas_path_jacobian(H, VX, 0.0, st.Ng, st.Np, HEALTH, channels=GAS_CHANNELS)
    sd, _ = inf.window_bound(H, VX, HEALTH, 400, 400, jacobian=paper4, channels=GAS_CHANNELS, noise={"T2": 1e-6})
    per_frame = inf.information_bound(H, VX, HEALTH)
    assert sd == pytest.approx(per_frame / np.sqrt(400), rel=0.03)


def test_the_day_comes_from_t2_or_t3_and_costs_the_health(point):
    """What issue 20 measured: the paper's gas path adds next to nothing to what T2 says of the day
    (its bound is T2's noise over sqrt(frames) within 1 %), and reading the day from a 1 K sensor
    for 40 s (800 frames) costs D_com over twice what 35 s of the health's frames alone would;
    T3 (T2 times the compressor's temperature ratio) reads the day too: with it the day's bound and
    D_com's are under 0.6 of what they are without (measured 0.015 / 0.035 K, 1.2e-4 / 2.8e-4)."""
    st, jac = point
    paper4 = inf.gas_path_jacobian(H, VX, 0.0, st.Ng, st.Np, HEALTH, channels=GAS_CHANNELS)
    sd, day = inf.window_bound(H, VX, HEALTH, 700, 800, jacobian=paper4, channels=GAS_CHANNELS)
    assert day == pytest.approx(DEFAULT_NOISE["T2"] / np.sqrt(800), rel=0.01)
    known, _ = inf.window_bound(H, VX, HEALTH, 700, 800, jacobian=paper4, channels=GAS_CHANNELS, noise={"T2": 1e-6})
    assert sd[0] > 2.0 * known[0]
    sd3, day3 = inf.window_bound(H, VX, HEALTH, 700, 800, jacobian=jac)
    known3, _ = inf.window_bound(H, VX, HEALTH, 700, 800, jacobian=jac, noise={"T2": 1e-6, "T3": 1e-6})
    assert day3 < 0.6 * day and sd3[0] < 0.6 * sd[0] and sd3[0] > known3[0], (day3, day, sd3, sd)
    with pytest.raises(ValueError, match="gas-path channels"):
        inf.window_bound(H, VX, HEALTH, 700, 800, jacobian=jac, channels=GAS_CHANNELS)
    with pytest.raises(ValueError):
        inf.window_bound(H, VX, HEALTH, 10, 5, jacobian=jac)


@pytest.mark.slow
def test_the_bound_report_on_one_point_and_one_flight(tmp_path, monkeypatch):
    """``report --only bound`` end to end, cut to one point, one flight and one seed: the report and
    its figure are written, the floor falls as T2's noise does and is higher without T3, and mrr, flown with the
    contract's T2, does not beat the floor by more than one seed's luck allows (the floor is an
    expectation: one seed may fall below it, not to a tenth of it)."""
    from turboshaft.evaluation import paper
    from turboshaft.reports import bound_report
    from turboshaft.studies import flights

    monkeypatch.setattr(paper, "POINTS", ("fig7",))
    monkeypatch.setattr(flights, "suite", lambda: [flights.get("heavy")])
    path = bound_report.run(tmp_path, seeds=1, flight_seeds=1, log=None, workers=1)
    text = path.read_text()
    assert (tmp_path / "bound.png").stat().st_size > 10_000
    row = next(line for line in text.splitlines() if line.startswith("| fig7 |"))
    cells = [float(c) for c in row.strip("|").split("|")[1:]]
    n = len(bound_report.T2_LEVELS)
    floors, without_t3, flown_1k = cells[:n], cells[n], cells[n + 1]
    assert all(a >= b for a, b in zip(floors, floors[1:])), floors
    assert without_t3 > 1.5 * floors[0]             # at fig7 the day is most of the floor, and T3 reads it
    assert flown_1k > 0.1 * floors[0]
    assert "| heavy |" in text


def test_the_worst_window_floor_is_the_expected_worst_window_of_an_estimator_at_the_bound():
    """Three windows of one health, then one of another: against a direct simulation of the
    efficient estimator (the mean of every frame since the change, frames of white noise), the
    expected largest E1 over the windows, which is above the largest of the windows' own floors;
    one window alone is its own floor."""
    from turboshaft.evaluation.metrics import e1_components

    rng = np.random.default_rng(7)
    sd_frame = np.array([4e-3, 3e-3, 2e-3])
    truth_a, truth_b = np.array([-0.01, -0.02, 0.01]), np.array([-0.02, -0.02, 0.01])
    ends_a, n_b = (40, 90, 200), 60                  # frames since the change at each window's end
    rows = [{"E1_floor_pct": inf.e1_floor(sd_frame, truth_a, n), "sd": (sd_frame / np.sqrt(n)).tolist(),
             "D_true": dict(zip(("D_com", "D_gas", "D_pow"), truth_a)), "health_frames": n, "since": 0}
            for n in ends_a]
    rows.append({"E1_floor_pct": inf.e1_floor(sd_frame, truth_b, n_b), "sd": (sd_frame / np.sqrt(n_b)).tolist(),
                 "D_true": dict(zip(("D_com", "D_gas", "D_pow"), truth_b)), "health_frames": n_b, "since": 300})
    draws = 20000
    frames = rng.standard_normal((draws, ends_a[-1], 3)) * sd_frame
    csum = np.cumsum(frames, axis=1)
    e1 = [100 * e1_components(truth_a + csum[:, n - 1] / n, np.broadcast_to(truth_a, (draws, 3))).max(axis=1)
          for n in ends_a]
    later = rng.standard_normal((draws, n_b, 3)).mean(axis=1) * sd_frame
    e1.append(100 * e1_components(truth_b + later, np.broadcast_to(truth_b, (draws, 3))).max(axis=1))
    direct = float(np.max(e1, axis=0).mean())
    floor = inf.worst_window_floor(rows)
    assert floor == pytest.approx(direct, rel=0.02), (floor, direct)
    assert floor > 1.05 * max(r["E1_floor_pct"] for r in rows)
    assert inf.worst_window_floor(rows[:1]) == pytest.approx(rows[0]["E1_floor_pct"], rel=0.02)
    assert np.isnan(inf.worst_window_floor([{**rows[0], "E1_floor_pct": float("nan")}]))


def test_the_floor_of_window_means_of_an_estimator_efficient_at_every_frame():
    """What a flight judges is a window's *mean* of per-frame estimates. Against a direct
    simulation of the estimator efficient at every frame (the running mean since the change, white
    frames): the variance of each window's mean (window_mean_moments), and the expected worst
    window over three windows of one health (worst_window_floor(every_frame=True)), which lies above
    the end-of-window floor of the same windows."""
    from turboshaft.evaluation.metrics import e1_components

    rng = np.random.default_rng(11)
    sd_frame = np.array([4e-3, 3e-3, 2e-3])
    truth = np.array([-0.01, -0.02, 0.01])
    windows = ((20, 40), (60, 90), (150, 200))       # frames since the change [from, to)
    rows = []
    for a, b in windows:
        var = np.array([sd_frame**2 / (f + 1) for f in range(a, b)])
        var_mean, var_avg = inf.window_mean_moments(var)
        rows.append({"E1_floor_pct": inf.e1_floor(sd_frame, truth, b), "sd": (sd_frame / np.sqrt(b)).tolist(),
                     "sd_mean": np.sqrt(var_mean).tolist(), "var_avg": var_avg.tolist(),
                     "D_true": dict(zip(("D_com", "D_gas", "D_pow"), truth)), "health_frames": b, "since": 0})
    draws = 20000
    running = np.cumsum(rng.standard_normal((draws, windows[-1][1], 3)) * sd_frame, axis=1)
    running /= np.arange(1, windows[-1][1] + 1)[None, :, None]
    means = [running[:, a:b].mean(axis=1) for a, b in windows]
    for (a, b), m, r in zip(windows, means, rows):
        np.testing.assert_allclose(m.std(axis=0), r["sd_mean"], rtol=0.03)
    direct = float(np.max([100 * e1_components(truth + m, np.broadcast_to(truth, (draws, 3))).max(axis=1)
                           for m in means], axis=0).mean())
    floor = inf.worst_window_floor(rows, every_frame=True)
    assert floor == pytest.approx(direct, rel=0.02), (floor, direct)
    assert floor > 1.05 * inf.worst_window_floor(rows)
