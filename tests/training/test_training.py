"""Training data, the shipped estimator and its regeneration."""

import numpy as np
import pytest

from turboshaft.estimation.registry import shipped_model_path
from turboshaft.learning import load_model
from turboshaft.signals import PAPER_INPUTS
from turboshaft.training import fit as train
from turboshaft.training.data import CANDIDATES, grid_data, input_ranges, training_set

# its module fixtures built once, on one worker (make test runs with --dist loadgroup)
pytestmark = pytest.mark.xdist_group("grid")


@pytest.mark.slow
def test_training_data_is_reproducible_and_drawn_without_replacement(grid):
    a = training_set(grid=grid, seed=4)
    b = training_set(grid=grid, seed=4)
    c = training_set(grid=grid, seed=5)
    np.testing.assert_array_equal(a.X, b.X)
    np.testing.assert_array_equal(a.Y, b.Y)
    assert not np.array_equal(a.X, c.X)
    assert a.X.shape == (2160, 8) and a.X_test.shape == (1000, 8)
    assert set(map(tuple, np.unique(a.Y, axis=0))) <= set(map(tuple, grid.health))
    assert grid_data().key == grid.key                      # the second call hits the cache
    assert set(CANDIDATES) >= {"H", "Vx", "Ng", "Np", "p3", "p44", "T44", "T45"}


def test_shipped_estimators_record_their_settings():
    """mrr-paper has the paper's Q, epsilon, gamma, v; mrr-level the cross-validated ones recorded
    in its file; both are MRR-LSSVR on the eight channels with N = 2160."""
    for method in ("mrr-level", "mrr-paper"):
        m = load_model(shipped_model_path(method))
        assert type(m).__name__ == "MRRLSSVR"
        assert m.input_names_ == list(PAPER_INPUTS) and m.output_names_ == ["D_com", "D_gas", "D_pow"]
        p, s = m.get_params(), m.metadata_["extra"]["settings"]
        assert (p["Q"], p["epsilon"], p["gamma"], p["v"]) == (s["Q"], s["epsilon"], s["gamma"], s["v"])
        assert m.n_support_ == s["Q"]                       # Q honoured
        assert m.metadata_["extra"]["training"]["n_train"] == 2160
        assert m.metadata_["extra"]["training"]["noise_scale"] == s["noise_scale"]
    p = load_model(shipped_model_path("mrr-paper")).get_params()
    assert (p["Q"], p["epsilon"], p["gamma"], p["v"]) == (300, 0.0, 2.0**18, 1.2)


@pytest.mark.slow
def test_train_regenerates_the_shipped_models(grid, tmp_path):
    """Same support vectors and the same predictions. Not the same dual coefficients to the last
    digits: at gamma = 2^18 they are ill-conditioned, and OpenBLAS picks its kernels by CPU
    (DYNAMIC_ARCH), so another processor moves them by up to 7e-4 relative (measured, AMD EPYC
    against the machine the models were trained on) while the predictions agree to 4e-11."""
    report = train.run(out_dir=tmp_path, ps=False, log=lambda *a: None)
    X = training_set(grid=grid, noise=False).X_test
    for method in ("mrr-level", "mrr-paper"):
        new, shipped = load_model(tmp_path / shipped_model_path(method).name), load_model(shipped_model_path(method))
        np.testing.assert_array_equal(new.support_indices_, shipped.support_indices_)
        np.testing.assert_allclose(new.predict(X), shipped.predict(X), rtol=0, atol=1e-8)   # 3e-7 of full scale
        np.testing.assert_allclose(new.dual_coef_, shipped.dual_coef_, rtol=1e-2, atol=1e-9)
        # the paper's Fig. 4 test, noise-free held-out samples: mean error at most 10 per mille of full
        # scale (measured mrr-level 2.8 / 1.5 / 0.4). mrr-paper is trained with the noise level the
        # cross-validation chose for the paper's v, gamma, Q (0.3 x sensor), which buys accuracy on
        # noisy frames (D_com 35 per mille against 88 trained without noise) with noise-free
        # accuracy: 11.2 / 7.8 / 3.1 measured, at most 15 here
        limit = 0.010 if method == "mrr-level" else 0.015
        for name, e in report["estimators"][method]["held_out_noise_free"].items():
            assert e["mean"] <= limit, (method, name, e)


@pytest.mark.slow
def test_ps_ranks_the_candidates(grid):
    from turboshaft.learning import select_parameters
    from turboshaft.training.data import add_noise

    rng = np.random.default_rng(1)
    X = np.column_stack([grid.variables[n] for n in CANDIDATES])
    idx = rng.choice(len(X), size=400, replace=False)
    res = select_parameters(add_noise(X[idx], CANDIDATES, rng), grid.health[idx], CANDIDATES, n_keep=8)
    assert sorted(res.ranking) == sorted(CANDIDATES)
    # the flight condition and the gas-generator speed carry the most information
    assert {"H", "Vx", "Ng", "p3"} <= set(res.ranking[:8])


@pytest.mark.slow
def test_cross_validation_reads_every_q_off_one_path(grid):
    """The search scores smaller Q from the coefficients kept along the largest fit's path:
    they equal a fit made with that Q (the selection is greedy), so the table is exact."""
    from turboshaft.learning import MRRLSSVR
    from turboshaft.training import search as selection

    clean = training_set(grid=grid, noise=False)
    ranges = input_ranges(grid)
    long = MRRLSSVR(Q=120, v=0.6, input_ranges=ranges).fit(clean.X[:600], clean.Y[:600], keep_coef_at=(60,))
    short = MRRLSSVR(Q=60, v=0.6, input_ranges=ranges).fit(clean.X[:600], clean.Y[:600])
    np.testing.assert_array_equal(long.support_indices_[:60], short.support_indices_)
    theta = long.coef_at_[60]
    np.testing.assert_allclose(theta[1:], short.dual_coef_, rtol=1e-7, atol=1e-9 * np.abs(theta).max())
    np.testing.assert_allclose(theta[0], short.intercept_, rtol=1e-7, atol=1e-9)

    rows = selection.search(v_grid=(0.6, 1.2), gamma_grid=(2.0**18,), noise_grid=(0.0,), q_grid=(60, 120),
                            folds=2, draws=5, workers=1, log=lambda *a: None)
    assert len(rows) == 4 and [r["cv_e1_pct"] for r in rows] == sorted(r["cv_e1_pct"] for r in rows)
    assert all(np.isfinite(r["cv_e1_pct"]) and r["cv_e1_pct"] > 0 for r in rows)
    chosen = train.selected_settings(rows + [dict(rows[-1], v=1.2, Q=300, cv_e1_pct=99.0)])
    assert chosen["mrr-level"]["v"] == rows[0]["v"] and chosen["mrr-level"]["Q"] == rows[0]["Q"]
    assert (chosen["mrr-paper"]["v"], chosen["mrr-paper"]["Q"]) == (1.2, 300)


@pytest.mark.slow
def test_ps_over_the_operating_range_with_t2():
    """``train --ps-range``: PS over the paper's 17 candidates and T2 on 512 operating-range states
    (H, Vx, ISA -20..+30 K, Ng, Np, the health; Sobol). Every candidate is ranked once; the
    operating point the gain is learned on (H, Vx, Ng, Np) and p3 are kept, as on the level line
    (on 1024 states, two noise draws: T45 or T46 first, T3, p3, p43 or p44, Ng, H, p45, Vx, Np
    kept, T2 tenth). The engine model's stations 4.2-4.4 carry one pressure (p42 = p43 = p44 exactly, as
    in the report's model: no loss there), so which of them a draw keeps is the noise's choice."""
    from turboshaft.training.fit import rank_candidates
    from turboshaft.training.tracking import range_states

    variables, health = range_states(512, workers=1)
    assert len(health) >= 480 and set(variables) == {*CANDIDATES, "T2"}
    np.testing.assert_array_equal(variables["p43"], variables["p44"])
    r = rank_candidates(variables, health, n_samples=512, n_keep=9, log=None)
    assert sorted(r["ranking"]) == sorted(variables) and len(r["kept"]) == 9
    assert {"H", "Vx", "Ng", "p3"} <= set(r["kept"]), r["ranking"]
    assert r["ranking"].index("T2") < len(r["ranking"]) - 3, r["ranking"]   # it carries the day: not among the last
