import numpy as np
import pytest

from turboshaft.errors import DimensionError
from turboshaft.learning import select_parameters
from turboshaft.learning.synthetic import smooth_problem


def test_irrelevant_inputs_rank_last():
    X, Y = smooth_problem(n=250, d=6, seed=2, noise=0.01)   # inputs 3, 4, 5 are irrelevant
    names = ["a", "b", "c", "junk1", "junk2", "junk3"]
    calls = []
    res = select_parameters(X, Y, names, n_keep=3, gamma=1e3, v=1.2, progress=lambda *a: calls.append(a))
    assert set(res.ranking[:3]) == {"a", "b", "c"}
    assert set(res.ranking[3:]) == {"junk1", "junk2", "junk3"}
    assert res.kept == ["a", "b", "c"]
    assert len(res.eliminated) == 5 and res.eliminated[0].startswith("junk")
    # Delta of a relevant input exceeds every irrelevant one's in the first round (Eq. 10)
    d = res.delta_first_round
    assert min(d[n] for n in "abc") > max(d[n] for n in ("junk1", "junk2", "junk3"))
    assert calls and calls[-1][0] == calls[-1][1]


def test_delta_matches_its_definition_eq10():
    """Delta(i) = sum_m |Y_m^T (alpha_m - alpha_m(i))| from two independent full solves."""
    from turboshaft.learning import LSSVR

    X, Y = smooth_problem(n=120, d=4, seed=5)
    res = select_parameters(X, Y, ["a", "b", "c", "d"], gamma=100.0, v=1.0)
    T = (Y - Y.mean(0)) / Y.std(0)
    full = LSSVR(gamma=100.0, v=1.0).fit(X, Y).dual_coef_
    without_b = LSSVR(gamma=100.0, v=1.0).fit(X[:, [0, 2, 3]], Y).dual_coef_
    # LSSVR scales Y by its std internally: alpha is in scaled units, like T
    expected = np.abs(np.einsum("im,im->m", T, full - without_b)).sum()
    assert res.delta_first_round["b"] == pytest.approx(expected, rel=1e-6)


def test_selection_errors():
    X, Y = smooth_problem(n=50, d=4)
    with pytest.raises(DimensionError, match="4 names"):
        select_parameters(X[:, :3], Y, ["a", "b", "c", "d"])
    with pytest.raises(ValueError, match="n_keep must be between 1 and 4"):
        select_parameters(X, Y, ["a", "b", "c", "d"], n_keep=5)
    with pytest.raises(ValueError, match="unique"):
        select_parameters(X, Y, ["a", "a", "c", "d"])
