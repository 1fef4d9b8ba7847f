import pytest

from turboshaft.engine import units as u
from turboshaft.engine.engine import FlightCondition, TurboshaftEngine

# NASA TM-100991 Table B.1 (pdf p.67): sea-level standard day, Np = 20895 rpm, per engine.
# shp: (Ng rpm, Wf lbm/hr, Ps3 psia, T41 degR, P45 psia, T45 degR)
TABLE_B1 = {
    "hover": (911.1, (41638.0, 476.3, 176.34, 2292.0, 37.42, 1632.0)),
    "level 80 kt": (552.6, (39768.0, 349.3, 142.13, 2102.0, 30.66, 1501.0)),
    "descent 80 kt": (302.6, (38072.0, 267.7, 114.27, 1982.0, 25.54, 1424.0)),
}
NP_TABLE_B1 = 100.0 * 20895.0 / 20900.0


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
