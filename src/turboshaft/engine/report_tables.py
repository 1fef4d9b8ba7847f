"""The report's published trims, defined once (NASA TM-100991 Table B.1, pdf p. 67), in the
report's units as printed: sea-level standard day, Np = 20895 rpm, per engine.

``TABLE_B1[name] = (shp, (Ng rpm, Wf lbm/hr, Ps3 psia, T41 degR, P45 psia, T45 degR))``; the
report takes P2 and T2 equal to ambient (Eqs. 1-2: no ram recovery)."""

TABLE_B1 = {
    "hover": (911.1, (41638.0, 476.3, 176.34, 2292.0, 37.42, 1632.0)),
    "level 80 kt": (552.6, (39768.0, 349.3, 142.13, 2102.0, 30.66, 1501.0)),
    "descent 80 kt": (302.6, (38072.0, 267.7, 114.27, 1982.0, 25.54, 1424.0)),
}
#: the trims' power-turbine speed, % of the 20900 rpm rated
NP_TABLE_B1 = 100.0 * 20895.0 / 20900.0


def report_condition():
    """The flight condition of the Table B.1 trims (sea level, static, no ram recovery)."""
    from turboshaft.engine.engine import FlightCondition

    return FlightCondition(0.0, 0.0, ram_recovery=0.0)


def trim_b1(name: str, engine=None):
    """(engine, state) of the Table B.1 trim ``name`` at the report's shaft power."""
    from turboshaft.engine import units as u
    from turboshaft.engine.engine import TurboshaftEngine

    if name not in TABLE_B1:
        raise ValueError(f"unknown Table B.1 trim {name!r}; one of {', '.join(TABLE_B1)}")
    e = engine or TurboshaftEngine()
    return e, e.trim(report_condition(), power=TABLE_B1[name][0] * u.HP, np_pct=NP_TABLE_B1)
