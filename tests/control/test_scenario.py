import pytest

from turboshaft.control.scenario import BUILTIN, GROUPS, Scenario, get


def test_paper_cases_are_built_in():
    for name in ("fig6", "fig7", "fig8", *GROUPS["table2"], *GROUPS["table3"]):
        s = get(name)
        assert s.health_events and s.health_events[0][0] == 5.0
    f8 = get("fig8")
    assert f8.condition(0.0) == (800.0, 30.0, 0.0)
    assert f8.health_at(4.9).D_com == 0.0 and f8.health_at(5.0).as_dict()["D_gas"] == -0.03


def test_toml_file_with_ramps_and_events(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text('''
name = "mine"
duration = 60.0
[initial]
altitude = 100.0
speed = 10.0
[[events]]
t = 10.0
ramp = { speed = 30.0, altitude = 300.0, duration = 20.0 }
[[events]]
t = 35.0
health = { D_gas = -0.02 }
''')
    s = get(str(p))
    assert s.condition(5.0) == (100.0, 10.0, 0.0)
    H, V, climb = s.condition(20.0)
    assert V == pytest.approx(20.0) and H == pytest.approx(200.0) and climb == pytest.approx(10.0)
    assert s.condition(40.0) == (300.0, 30.0, 0.0)
    assert s.health_at(36.0).D_gas == -0.02


@pytest.mark.parametrize("text,message", [
    ('duration = 10\n[[events]]\nt = 1\nhealth = { D_x = 0.1 }', "unknown health parameter"),
    ('duration = 10\n[[events]]\nt = 1\nramp = { speed = 5, duration = 4 }\n[[events]]\nt = 2\nramp = { speed = 9, duration = 4 }', "overlap"),
    ('[[events]]\nt = 1\nhealth = {}', "missing key 'duration'"),
    ('duration = 10\n[[events]]\nt = 1\nramp = { torque = 5, duration = 4 }', "not speed or altitude"),
    ('duration = 10\n[[events]]\nt = 1\nwind = 3', "neither"),
    ('duration = [', "cannot read scenario"),
])
def test_bad_files_are_refused(tmp_path, text, message):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(ValueError, match=message):
        Scenario.load(p)


def test_unknown_name():
    with pytest.raises(ValueError, match="unknown scenario 'nope'"):
        get("nope")
    assert "accel" in BUILTIN and "climb" in BUILTIN
