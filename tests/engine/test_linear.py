"""2-DOF linear models at the Table B.1 trims against the report's Figures B1, B3, B5."""

from __future__ import annotations

import numpy as np
import pytest

from turboshaft.engine import units as u
from turboshaft.engine.linear import REPORT_FIGURES, identify_load, linearize, report_model
from turboshaft.engine.report_tables import report_condition, trim_b1


@pytest.fixture(scope="module")
def models():
    out = {}
    for trim in REPORT_FIGURES:
        eng, st = trim_b1(trim)
        ref = report_model(trim)
        J, slope = identify_load(eng, st, report_condition(), ref)
        out[trim] = (linearize(eng, st, report_condition(), J_load=J, load_slope=slope), ref, J)
    return out


def test_the_report_models_are_read_in_si():
    m = report_model("hover")
    A, b = m.in_report_units()
    assert A[0, 0] == -2.693 and A[1, 1] == -0.565
    assert b[0] == pytest.approx(0.1296e6) and m.b[0] == pytest.approx(0.1296e6 * u.RPM / u.LBM)
    with pytest.raises(ValueError, match="unknown trim"):
        report_model("cruise")


def test_the_gas_generator_row_matches_the_report_at_every_trim(models):
    """Measured: A_NG,NG -15.2 / +0.3 / -4.9 %, b_NG +6.3 / +4.6 / +7.7 % (hover, level, descent)."""
    for trim, (ours, ref, _) in models.items():
        assert ours.A[0, 0] == pytest.approx(ref.A[0, 0], rel=0.16), trim
        assert ours.b[0] == pytest.approx(ref.b[0], rel=0.10), trim
        assert abs(ours.A[0, 1]) < 1e-6 * abs(ours.A[0, 0])         # Ng does not feel Np (choked GG nozzle)


def test_with_the_report_load_identified_the_fuel_to_np_gain_is_predicted(models):
    """The load's inertia and slope come from A_NP,NG and A_NP,NP; b_NP is then a prediction
    (measured -12.7 / -2.6 / -10.4 %), and one dynamometer has one inertia at all three trims."""
    Js = []
    for trim, (ours, ref, J) in models.items():
        np.testing.assert_allclose(ours.A[1], ref.A[1], rtol=1e-6)
        assert ours.b[1] == pytest.approx(ref.b[1], rel=0.15), trim
        np.testing.assert_allclose(ours.eigenvalues[1], ref.eigenvalues[1], rtol=1e-6)
        Js.append(J)
    assert max(Js) / min(Js) < 1.10


def test_linearize_command_prints_every_trim(capsys):
    from turboshaft.cli import main

    assert main(["linearize"]) == 0
    out = capsys.readouterr().out
    assert all(f"Fig. B{n}" in out for n in (1, 3, 5)) and "eigenvalues" in out
