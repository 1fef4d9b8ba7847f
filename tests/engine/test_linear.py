"""Linear models at the Table B.1 trims against the report's Figures B1-B12 (2-, 3-, 5- and
6-DOF), the 3-DOF model against a direct nonlinear simulation and the 5-DOF model against the
2-DOF one."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm

from turboshaft.engine import constants as k
from turboshaft.engine import units as u
from turboshaft.engine.dynamics import EngineTransient
from turboshaft.engine.linear import fit_tct41, identify_load, linearize, report_model
from turboshaft.engine.report_tables import TABLE_B1, report_condition, trim_b1


@pytest.fixture(scope="module")
def trims():
    """name -> (engine, state, cond, (J_load, slope)), the load identified from the 2-DOF NP row:
    the engine's smooth variant (PCHIP maps), whose 1e-4 central differences are local slopes
    (the report's own extraction, from the engine as it runs, is judged below)."""
    from turboshaft.engine.engine import TurboshaftEngine
    from turboshaft.engine.maps import load_t700_maps

    out = {}
    for trim in TABLE_B1:
        eng, st = trim_b1(trim, TurboshaftEngine(maps=load_t700_maps("pchip")))
        out[trim] = (eng, st, report_condition(), identify_load(eng, st, report_condition(), report_model(trim)))
    return out


def _model(trims, trim, dof):
    eng, st, cond, load = trims[trim]
    return linearize(eng, st, cond, *load, dof=dof)


def test_the_report_models_are_read_in_si():
    m = report_model("hover")
    A, b, _ = m.in_report_units()
    assert A[0, 0] == -2.693 and A[1, 1] == -0.565
    assert b[0] == pytest.approx(0.1296e6) and m.b[0] == pytest.approx(0.1296e6 * u.RPM / u.LBM)
    m3 = report_model("hover", 3)
    assert m3.states == ("NG", "NP", "T41")
    # A_NG,T41 = 14.72 rpm/s per degR; d_T41 = 5294 degR per lbm/s
    assert m3.A[0, 2] == pytest.approx(14.72 * u.RPM / u.RANKINE) and m3.d[2] == pytest.approx(5294 * u.RANKINE / u.LBM)
    A3, b3, d3 = m3.in_report_units()
    assert A3[2, 0] == pytest.approx(0.05148) and b3[2] == pytest.approx(-3011) and d3[2] == pytest.approx(5294)
    with pytest.raises(ValueError, match="unknown trim"):
        report_model("cruise")
    with pytest.raises(ValueError, match="2, 3, 5 or 6"):
        report_model("hover", 4)
    m5 = report_model("descent 80 kt", 5)                    # A_P41,P3 = 3803 psia/s per psia
    assert m5.states[2:] == ("P3", "P41", "P45") and m5.A[3, 2] == pytest.approx(3803)


def test_the_gas_generator_row_matches_the_report_at_every_trim(trims):
    """Measured: A_NG,NG -11.9 / +2.8 / -0.9 %, b_NG (hover, level, descent) within 6 %."""
    for trim in TABLE_B1:
        ours, ref = _model(trims, trim, 2), report_model(trim)
        assert ours.A[0, 0] == pytest.approx(ref.A[0, 0], rel=0.13), trim
        assert ours.b[0] == pytest.approx(ref.b[0], rel=0.10), trim
        assert abs(ours.A[0, 1]) < 1e-6 * abs(ours.A[0, 0])         # Ng does not feel Np (choked GG nozzle)


def test_with_the_report_load_identified_the_fuel_to_np_gain_is_predicted(trims):
    """The load's inertia and slope come from A_NP,NG and A_NP,NP; b_NP is then a prediction
    (within 5.2 % measured), and one dynamometer has one inertia at all three trims."""
    for trim in TABLE_B1:
        ours, ref = _model(trims, trim, 2), report_model(trim)
        np.testing.assert_allclose(ours.A[1], ref.A[1], rtol=1e-6)
        assert ours.b[1] == pytest.approx(ref.b[1], rel=0.15), trim
        np.testing.assert_allclose(ours.eigenvalues[1], ref.eigenvalues[1], rtol=1e-6)
    Js = [load[0] for *_, load in trims.values()]
    assert max(Js) / min(Js) < 1.10


def test_the_heat_sink_model_matches_the_reports_three_state_models(trims):
    """Figs B7, B9, B11 with the report's TCT41 (measured: the heat sink's pole A_T41,T41 and the
    feed-through d_T41 within 10 %, b_T41 within 10 % but at descent, -24 %; slow eigenvalues
    -0.398 / -0.357 / -0.343 against -0.378 / -0.353 / -0.357 at hover / level / descent)."""
    for trim in TABLE_B1:
        ours, ref = _model(trims, trim, 3), report_model(trim, 3)
        assert ours.A[0, 2] == pytest.approx(ref.A[0, 2], rel=0.15), trim      # turbine power per T41
        assert ours.A[1, 2] == pytest.approx(ref.A[1, 2], rel=0.16), trim      # PT torque per T41: predicted
        assert ours.A[2, 2] == pytest.approx(ref.A[2, 2], rel=0.10), trim      # the heat sink's own pole
        assert ours.d[2] == pytest.approx(ref.d[2], rel=0.10), trim            # the lead's direct feed-through
        assert ours.b[2] == pytest.approx(ref.b[2], rel=0.10 if trim != "descent 80 kt" else 0.26), trim
        assert abs(ours.A[2, 1]) < 1e-9 and not ours.d[:2].any()
        # the slow (heat-soak) mode within 6 % at every trim
        assert ours.eigenvalues[-1] == pytest.approx(ref.eigenvalues[-1], rel=0.06), trim


def test_the_printed_tct41_is_what_the_three_state_models_give(trims):
    """Fitting Eq. 51's constant to the report's T41 rows gives back Table A.1's 0.29 within 10 %
    (0.275 measured; 0.272 / 0.295 / 0.265 trim by trim): the check on how the illegible Eq. 51
    is read."""
    tct, rms = fit_tct41({t: v[:3] for t, v in trims.items()}, {t: v[3] for t, v in trims.items()})
    assert tct == pytest.approx(0.29, rel=0.10)
    assert k.TCT41 == pytest.approx(0.29 * u.LBM / u.RANKINE**0.5)
    assert rms < 0.10


def test_the_three_state_model_predicts_a_small_fuel_step_of_the_nonlinear_engine(trims):
    """Independent of the report: a +1 % fuel step through the nonlinear transient (heat sink on,
    the identified load) against the linear model's own step response, T41 = z3 + d Wf."""
    eng, st, cond, (J, slope) = trims["level 80 kt"]
    lin = _model(trims, "level 80 kt", 3)
    tr = EngineTransient(eng, st, cond, J_load=J, max_substep=0.01)
    dwf, dt, n = 0.01 * st.Wf, 0.01, 300
    p0, q0 = tr.w_pt, st.torque
    got = []
    for _ in range(n):
        s = tr.step(dt, st.Wf + dwf, load_torque=q0 + slope * (tr.w_pt - p0))
        got.append((s.Ng / 100 * k.NG_RATED - st.Ng / 100 * k.NG_RATED, s.T41 - st.T41))
    got = np.array(got)
    # exact zero-order-hold discretisation of the linear model
    A, b = lin.A, lin.b
    Ad = expm(A * dt)
    bd = np.linalg.solve(A, (Ad - np.eye(3)) @ b)
    z, want = np.zeros(3), []
    for _ in range(n):
        z = Ad @ z + bd * dwf
        want.append((z[0], z[2] + lin.d[2] * dwf))
    want = np.array(want)
    for col, name in ((0, "Ng"), (1, "T41")):
        err = np.max(np.abs(got[:, col] - want[:, col])) / np.max(np.abs(want[:, col]))
        assert err < 0.03, (name, err)
    # the heat sink's lead: T41 jumps by d Wf at once, a fraction tau1/tau2 of the jump the
    # engine without it makes
    assert got[0, 1] == pytest.approx(lin.d[2] * dwf, rel=0.1)
    bare = EngineTransient(eng, st, cond, J_load=J, max_substep=0.01, heat_sink=False)
    jump = bare.step(dt, st.Wf + dwf, load_torque=q0).T41 - st.T41
    assert 0.5 * jump < got[0, 1] < 0.8 * jump


def test_the_volume_dynamics_engine_is_at_rest_at_a_trim(trims):
    """Every trim of the quasi-steady engine balances every volume of the full-dynamics one."""
    from turboshaft.engine.volumes import volume_rates

    for eng, st, cond, _ in trims.values():
        r = volume_rates(eng, cond, st.Ng / 100 * k.NG_RATED, st.Np / 100 * k.NP_RATED, st.p3, st.p41, st.p44, st.Wf,
                         st.torque)
        assert abs(r.dP3) < 1e-3 * st.p3 and abs(r.dP41) < 1e-3 * st.p41 and abs(r.dP45) < 1e-3 * st.p44   # Pa/s
        assert abs(r.dNg) < 1e-4 and abs(r.dNp) < 1e-4       # rad/s^2, against Ng ~ 4400 rad/s


def test_the_five_state_model_reduces_to_the_two_state_one(trims):
    """Setting the pressures' rates to zero (singular perturbation) in the 5-DOF model gives the
    quasi-steady 2-DOF model: two different codes, one engine (the report's 'reduced-order'
    column of its Table 1)."""
    for trim in TABLE_B1:
        m5, m2 = _model(trims, trim, 5), _model(trims, trim, 2)
        A, b = m5.A, m5.b
        s, f = slice(0, 2), slice(2, 5)
        Aff_inv = np.linalg.inv(A[f, f])
        A_red = A[s, s] - A[s, f] @ Aff_inv @ A[f, s]
        b_red = b[s] - A[s, f] @ Aff_inv @ b[f]
        np.testing.assert_allclose(A_red, m2.A, rtol=2e-3, atol=1e-6)
        np.testing.assert_allclose(b_red, m2.b, rtol=2e-3)


#: the elements outside 15 % of the report's (measured): at hover the gas-generator turbine
#: sits at P45/P41 = 0.2144, 0.0006 below a digitized f7 breakpoint where the map's slope halves;
#: the report's A_NG,P45 implies -424 Btu/lbm per unit pressure ratio there, the interpolants of
#: the six digitized points give -335 to -358 (PCHIP -339), linear interpolation -526
KNOWN_OFF = {("hover", 3): {"A_NG,NG", "A_T41,NG"}, ("hover", 5): {"A_NG,P45"},
             ("hover", 6): {"A_NG,P41", "A_NG,P45", "A_P45,P41"}, ("descent 80 kt", 3): {"b_T41"}}
#: eigenvalues outside 10 % (measured): the gas-generator pole at hover, 12-15 % fast
KNOWN_EIG_OFF = {("hover", 2): 1, ("hover", 3): 1, ("hover", 5): 1}


@pytest.mark.parametrize("dof", [2, 3, 5, 6])
def test_every_figure_meets_the_tolerances_but_the_known_exceptions(dof):
    """Figs B1-B12: every element at least 5 % of its row's largest within 15 %, every eigenvalue
    within 10 %, but for the exceptions listed (and the printed 6-DOF spectra, which have an
    unstable or an oscillatory mode and are not the engine's)."""
    from turboshaft.engine.linear import judge

    for trim in TABLE_B1:
        r = judge(trim, dof)
        off = {e["element"] for e in r["elements"] if e["significant"] and "note" not in e and abs(e["error"]) > 0.15}
        assert off <= KNOWN_OFF.get((trim, dof), set()), (trim, dof, off)
        assert r["eigenvalues_judged"] - r["eigenvalues_within"] <= KNOWN_EIG_OFF.get((trim, dof), 0), (trim, dof, r)
        assert r["eigenvalues_judged"] == (0 if dof == 6 else dof)


@pytest.mark.parametrize("dof", [2, 3, 5, 6])
def test_extracted_as_the_report_did_every_figure_meets_the_tolerances(dof):
    """With the report's own method (straight-segment map lookups, 1 % central differences) the
    hover exceptions above disappear: 140 of 141 judged elements within 15 % and every judged
    eigenvalue within 10 % (measured); the one left is the descent's 3-DOF b_T41 (-22 %)."""
    from turboshaft.engine.linear import REPORT_METHOD, judge

    for trim in TABLE_B1:
        r = judge(trim, dof, **REPORT_METHOD)
        off = {e["element"] for e in r["elements"] if e["significant"] and "note" not in e and abs(e["error"]) > 0.15}
        assert off <= ({"b_T41"} if (trim, dof) == ("descent 80 kt", 3) else set()), (trim, dof, off)
        assert r["eigenvalues_within"] == r["eigenvalues_judged"], (trim, dof, r["eigenvalues"])


def test_the_volume_dynamics_match_the_reports_pressure_rows(trims):
    """Figs B2-B6 and B8-B12, the P3 and P41 rows within 2 % everywhere; the 5-DOF eigenvalues
    within 4.1 % at level flight and descent, the P45 mode 14 % and the Ng mode 8 % fast at hover."""
    for trim in TABLE_B1:
        for dof in (5, 6):
            (A, _, _), (Ar, _, _) = _model(trims, trim, dof).in_report_units(), report_model(trim, dof).in_report_units()
            for i in (2, 3):                                    # the P3 and P41 rows, in the report's units
                big = np.abs(Ar[i]) >= 0.05 * np.max(np.abs(Ar[i]))
                np.testing.assert_allclose(A[i][big], Ar[i][big], rtol=0.02, err_msg=f"{trim} {dof} row {i}")
        ev, er = _model(trims, trim, 5).eigenvalues, report_model(trim, 5).eigenvalues
        np.testing.assert_allclose(ev, er, rtol=0.14 if trim == "hover" else 0.041)


def test_linearize_command_prints_every_model(capsys, tmp_path):
    from turboshaft.cli import main

    md = tmp_path / "linear.md"
    assert main(["linearize", "--markdown", str(md)]) == 0
    out = capsys.readouterr().out
    assert all(f"Fig. B{n}" in out for n in range(1, 13)) and "eigenvalues" in out
    text = md.read_text()
    assert all(text.count(f"| {n}-DOF") == 3 for n in (2, 3, 5, 6)) and "## 6-DOF, hover" in text
    assert "not judged: the printed matrix is unstable" in text          # the printed B8


@pytest.mark.parametrize("name,flags", [("linear.md", []), ("linear_report_method.md", ["--report-method"])])
def test_the_committed_report_is_current(tmp_path, name, flags):
    """reports/linear*.md are what `turboshaft linearize --markdown` writes from this engine."""
    from pathlib import Path

    from turboshaft.cli import main

    md = tmp_path / name
    assert main(["linearize", *flags, "--markdown", str(md)]) == 0
    committed = Path(__file__).parents[2] / "reports" / name
    assert md.read_text() == committed.read_text(), f"regenerate: turboshaft linearize {' '.join(flags)} --markdown reports/{name}"


def test_the_report_prints_only_what_its_rows_resolve():
    """Issue 33: on an AVX-512 machine the committed report differed in two elements printed
    from round-off (-6.395e-13 where this machine's BLAS gave 0, 0 where it gave -8.286e-13). A
    report is the same whatever round-off the central differences carry: each element moved by
    1e-12 of its row's largest (a thousand times the round-off seen, a ten-thousandth of the
    differences' truncation error) prints the same report."""
    import copy

    import numpy as np

    from turboshaft.commands.linearize import _row, _row_scales, markdown
    from turboshaft.engine.linear import judge
    from turboshaft.engine.report_tables import TABLE_B1

    results = [judge(t, d) for d in (2, 3, 5, 6) for t in TABLE_B1]
    rng = np.random.default_rng(0)
    for _ in range(3):
        moved = copy.deepcopy(results)
        for r in moved:
            rows = _row_scales(r["elements"])
            for e in r["elements"]:
                e["turboshaft"] += 1e-12 * rows[_row(e["element"])] * rng.choice([-1.0, 1.0])
        assert markdown(moved) == markdown(results)
