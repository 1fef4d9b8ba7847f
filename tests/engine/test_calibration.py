"""Calibration against NASA TM-100991 Table B.1 (pdf p.67), the report's three trims, with either
gas model: the report's station fits (no calibrated constant) and real gas (two, fitted here)."""

import pytest

from turboshaft.engine import units as u
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.report_tables import B1_COLUMNS

TRIMS = ("hover", "level 80 kt", "descent 80 kt")


@pytest.mark.parametrize("gas", ["report", "real"])
@pytest.mark.parametrize("trim", TRIMS)
def test_table_b1_within_half_a_percent(trim, gas, report_condition, table_b1, np_table_b1):
    """Measured: within 0.40 % (report gas, rms 0.19 %) and 0.42 % (real gas, rms 0.15 %)."""
    shp, printed = table_b1[trim]
    state = TurboshaftEngine(gas=gas).trim(report_condition, power=shp * u.HP, np_pct=np_table_b1)
    assert state.converged and not state.warnings
    for (name, unit, get), ref in zip(B1_COLUMNS, printed):
        err = get(state) / ref - 1.0
        assert abs(err) <= 0.005, f"{trim}, {gas} gas: {name} model {get(state):.2f} vs report {ref:.2f} {unit} ({100 * err:+.2f} %)"
    assert state.power == pytest.approx(shp * u.HP, rel=1e-8)


def test_the_default_gas_is_the_reports():
    assert TurboshaftEngine().gas.name == "report"
    with pytest.raises(ValueError, match="unknown gas model"):
        TurboshaftEngine(gas="ideal")
