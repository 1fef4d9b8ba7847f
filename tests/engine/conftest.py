import pytest

from turboshaft.engine import units as u
from turboshaft.engine.condition import FlightCondition
from turboshaft.engine.engine import TurboshaftEngine
from turboshaft.engine.report_tables import NP_TABLE_B1, TABLE_B1  # the published numbers' one home


@pytest.fixture(scope="session")
def report_condition():
    # the report takes P2 and T2 equal to ambient (Eqs. 1-2): no ram recovery
    return FlightCondition(0.0, 0.0, ram_recovery=0.0)


@pytest.fixture(scope="session")
def hover(report_condition):
    e = TurboshaftEngine()
    return e, e.trim(report_condition, power=TABLE_B1["hover"][0] * u.HP, np_pct=NP_TABLE_B1)


@pytest.fixture(scope="session")
def table_b1():
    return TABLE_B1


@pytest.fixture(scope="session")
def np_table_b1():
    return NP_TABLE_B1
