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
    ('duration = 10\n[[events]]\nt = 1\nhealth = { D_x = 0.1 }', "unknown key 'D_x' in the health at t=1.0"),
    ('duration = 10\n[[events]]\nt = 1\nramp = { speed = 5, duration = 4 }\n[[events]]\nt = 2\nramp = { speed = 9, duration = 4 }', "overlap"),
    ('[[events]]\nt = 1\nhealth = {}', "missing key 'duration'"),
    ('duration = 10\n[[events]]\nt = 1\nramp = { torque = 5, duration = 4 }', "unknown key 'torque' in the ramp"),
    ('duration = 10\n[[events]]\nt = 1\nwind = 3', "unknown key 'wind' in an event"),
    ('duration = [', "cannot read scenario"),
    # scenarios that would silently do nothing
    ("duration = 10.0\n[[events]]\nt = 12.0\nhealth = { D_com = -0.01 }\n", "t = 12 s is after the end"),
    ("duration = 10.0\n[[events]]\nt = 11.0\nramp = { speed = 5.0, duration = 2.0 }\n", "is after the end"),
    ("duration = 1e-9\n", "shorter than one frame"),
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


@pytest.mark.parametrize("text,message", [
    ('duration = 30.0\n[initial]\nspeeed = 10.0\n', "unknown key 'speeed' in \\[initial\\]; did you mean 'speed'"),
    ('duration = 30.0\ndurration = 4\n', "unknown key 'durration' in the file; did you mean 'duration'"),
    ('duration = 30.0\n[[events]]\nt = nan\nhealth = { D_com = -0.01 }\n', "event time t must be finite"),
    ('duration = 30.0\n[[events]]\nt = 5.0\nhealth = 5\n', "health at t=5.0 must be a table"),
    ('duration = 30.0\n[[events]]\nt = 5.0\nhealth = { D_com = "-0.01" }\n', "health D_com at t=5.0 must be a number"),
    ('duration = 30.0\n[[events]]\nt = 5.0\nramp = { speed = 30.0, duration = 5.0, rate = 1 }\n',
     "unknown key 'rate' in the ramp at t=5.0"),
    ('duration = inf\n', "duration must be finite"),
    ('duration = 30.0\n[initial]\naltitude = true\n', "initial altitude must be a number"),
])
def test_scenario_files_are_checked_key_by_key(tmp_path, text, message):
    """A typo or a non-number in a scenario file is refused with what and where, never run
    silently without it."""
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(ValueError, match=message):
        get(str(p))


def test_mass_day_and_health_ramps(tmp_path):
    """Every new key: mass and delta_T at t = 0 and as ramps, health ramps, judging windows."""
    from turboshaft.helicopter.rotor import PAPER_MASS

    p = tmp_path / "real.toml"
    p.write_text('''
duration = 100.0
[initial]
altitude = 300.0
speed = 20.0
mass = 7000.0
delta_T = 10.0
health = { D_pow = 0.01 }
[[events]]
t = 10.0
ramp = { mass = 6960.0, delta_T = 20.0, duration = 50.0 }
[[events]]
t = 20.0
ramp = { D_com = -0.02, D_pow = 0.02, duration = 40.0 }
[[events]]
t = 70.0
health = { D_com = -0.03 }
[[judge]]
from = 80.0
to = 100.0
''')
    s = get(str(p))
    assert s.mass == 7000.0 and s.delta_T == 10.0 and s.judge == [(80.0, 100.0)]
    f = s.flight(35.0)
    assert f.mass == pytest.approx(6980.0) and f.delta_T == pytest.approx(15.0) and f.altitude == 300.0
    assert s.flight(99.0).mass == pytest.approx(6960.0)
    h = s.health_at(40.0)
    assert h.D_com == pytest.approx(-0.01) and h.D_pow == pytest.approx(0.015)
    assert s.health_at(65.0).D_com == pytest.approx(-0.02) and s.health_at(75.0).D_com == -0.03
    # the frame (39.95, 40.0]: the ramps running set their values at its end
    assert s.health_changes(39.95, 40.0) == pytest.approx({"D_com": -0.01, "D_pow": 0.015})
    assert s.health_changes(65.0, 65.05) == {}
    # the ISA ramp, two health ramps and the event change the flight; the fuel burn (0.8 kg/s) does not
    assert s.changes() == [(10.0, 60.0), (20.0, 60.0), (20.0, 60.0), (70.0, 70.0)]
    # defaults: the paper's mass, a standard day
    d = Scenario.from_dict({"duration": 10.0})
    assert d.mass == PAPER_MASS and d.delta_T == 0.0 and d.flight(5.0).mass == PAPER_MASS


@pytest.mark.parametrize("text,message", [
    ("[initial]\nmass = 0.0\n", "mass at t = 0 = 0 is outside 4818.97 .. 9979.03 kg"),
    ("[initial]\nmass = -100.0\n", "mass at t = 0 = -100 is outside"),
    ("[initial]\nmass = 12000.0\n", "the airframe's empty to maximum gross mass"),
    ("[initial]\ndelta_T = 51.0\n", "delta_T at t = 0 = 51 is outside -50 .. 50 K"),
    ("[initial]\ndelta_t = 5.0\n", "unknown key 'delta_t' in \\[initial\\]; did you mean 'delta_T'"),
    ("[initial]\nmas = 5000.0\n", "did you mean 'mass'"),
    ("[[events]]\nt = 1\nramp = { D_comp = -0.02, duration = 60.0 }\n", "unknown key 'D_comp' in the ramp at t=1.0; "
     "did you mean 'D_com'"),
    ("[[events]]\nt = 1\nramp = { D_com = -0.3, duration = 60.0 }\n", "D_com \\(ramp target at t=1\\) = -0.3 is outside "
     "-0.2 .. 0.2"),
    ("[[events]]\nt = 1\nramp = { delta_T = -80.0, duration = 60.0 }\n", "delta_T \\(ramp target at t=1\\) = -80"),
    ("[[events]]\nt = 1\nramp = { mass = 20000.0, duration = 60.0 }\n", "mass \\(ramp target at t=1\\) = 20000"),
    ("[[events]]\nt = 1\nramp = { duration = 60.0 }\n", "ramps nothing"),
    ("[[events]]\nt = 1\nramp = { D_com = -0.02, duration = 20.0 }\n[[events]]\nt = 5\nhealth = { D_com = -0.01 }\n",
     "falls inside its ramp"),
    ("[[judge]]\nfrom = 5.0\nto = 50.0\n", "judging window 5.0..50.0 s"),
    ("[[judge]]\nfrom = 5.0\nuntil = 8.0\n", "unknown key 'until' in a judging window \\(valid: from, to\\)"),
])
def test_hostile_real_flight_values_are_refused(tmp_path, text, message):
    p = tmp_path / "bad.toml"
    p.write_text("duration = 30.0\n" + text)
    with pytest.raises(ValueError, match=message):
        get(str(p))


def test_the_flight_suite_loads_by_name():
    from turboshaft.control.scenario import flight_names

    names = flight_names()
    assert len(names) >= 8
    suite = [get(n) for n in names]
    assert any(s.delta_T > 0 for s in suite) and any(s.delta_T < 0 for s in suite)
    assert any(s.mass > 7000 for s in suite) and any(s.mass < 6000 for s in suite)
    assert any(r.quantity == "mass" for s in suite for r in s.ramps)            # a fuel burn
    assert any(r.quantity.startswith("D_") for s in suite for r in s.ramps)     # a slow drift
    assert any(s.condition(s.duration)[0] > s.altitude for s in suite)          # a climb
    assert any(s.condition(s.duration)[0] < s.altitude for s in suite)          # a descent
    with pytest.raises(ValueError, match="did you mean 'hot_day'"):
        get("hot_dya")


def test_scenario_files_are_bounded_and_bad_bytes_name_the_file(tmp_path):
    big = tmp_path / "big.toml"
    big.write_text("duration = 10.0\n" + "# padding\n" * 120_000)
    with pytest.raises(ValueError, match=r"big.toml: .* more than a scenario file holds"):
        get(str(big))
    bad = tmp_path / "latin.toml"
    bad.write_bytes(b"duration = 10.0\ndescription = \"caf\xe9\"\n")
    with pytest.raises(ValueError, match="cannot read scenario .*latin.toml"):
        get(str(bad))


def _load(tmp_path, text, name="s.toml"):
    p = tmp_path / name
    p.write_text(text)
    return Scenario.load(p)


def test_an_event_at_a_ramp_s_start_is_refused_and_two_values_at_once_too(tmp_path):
    """Issue 33 (2): D_com = -0.03 at t = 5 beside a D_com ramp from t = 5 was taken; the truth
    ramped 0 -> -0.009 and jumped to -0.03 at 15 s. One rule: a ramp starts from the value in
    force before it, so no event of its quantity may stand at its start (nor inside it); at its
    end the event follows it."""
    ramp = "[[events]]\nt = 5.0\nramp = { D_com = -0.01, duration = 10.0 }\n"
    with pytest.raises(ValueError, match="the D_com event at t=5 falls inside its ramp from t=5 to 15"):
        _load(tmp_path, "duration = 40.0\n[[events]]\nt = 5.0\nhealth = { D_com = -0.03 }\n" + ramp)
    s = _load(tmp_path, "duration = 40.0\n[[events]]\nt = 15.0\nhealth = { D_com = -0.03 }\n" + ramp)
    assert s.health_at(10.0).D_com == pytest.approx(-0.005) and s.health_at(15.0).D_com == -0.03
    two = "duration = 40.0\n[[events]]\nt = 5.0\nhealth = { D_com = -0.01 }\n[[events]]\nt = 5.0\nhealth = { D_com = -0.03 }\n"
    with pytest.raises(ValueError, match="two events set D_com at t=5"):
        _load(tmp_path, two)


@pytest.mark.parametrize("window", ["from = 10.01\nto = 10.04", "from = 0.001\nto = 0.049"])
def test_a_judging_window_without_a_frame_is_refused(tmp_path, window):
    """Issue 33 (4): a window between two frames judged nothing ("windows": [], E1 NaN, exit 0)."""
    with pytest.raises(ValueError, match="holds no frame"):
        _load(tmp_path, f"duration = 40.0\n[[judge]]\n{window}\n")
    assert _load(tmp_path, "duration = 40.0\n[[judge]]\nfrom = 10.01\nto = 10.05\n").judge == [(10.01, 10.05)]


def test_a_custom_case_too_short_to_judge_its_deterioration_is_refused():
    """Issue 33 (4): ``case custom --duration 5`` put the event on the last frame and judged the
    frames before it (E1 98 %)."""
    from turboshaft.studies.cases import custom_scenario

    with pytest.raises(ValueError, match="needs at least 10 s"):
        custom_scenario("custom", 0.0, 0.0, {"D_com": -0.01}, duration=5.0)
    assert custom_scenario("custom", 0.0, 0.0, {"D_com": -0.01}, duration=10.0).duration == 10.0


def test_a_mass_ramp_no_fuel_burn_makes_is_a_change_of_the_flight(tmp_path):
    """Issue 33 (6): 5,000 -> 9,900 kg in 0.05 s was taken as a fuel burn and judged through."""
    jump = _load(tmp_path, "duration = 60.0\n[initial]\nmass = 5000.0\n[[events]]\nt = 20.0\n"
                           "ramp = { mass = 9900.0, duration = 0.05 }\n")
    assert jump.changes() == [(20.0, 20.05)]
    burn = get("fuel_burn")                       # the suite's: 0.33 kg/s, a fuel burn run fast
    assert not [c for c in burn.changes() if any(r.quantity == "mass" and r.t0 == c[0] for r in burn.ramps)]


def test_scenario_files_that_are_not_regular_files_or_are_nested_deep_are_refused(tmp_path):
    """Issue 33 (7): a FIFO hung, /dev/zero read to a MemoryError, 5,000 nested '[' raised
    RecursionError; a UTF-8 byte-order mark was 'Invalid statement'."""
    import os

    fifo = tmp_path / "f.toml"
    os.mkfifo(fifo)
    with pytest.raises(ValueError, match="f.toml: it is a FIFO"):
        Scenario.load(fifo)
    link = tmp_path / "zero.toml"
    link.symlink_to("/dev/zero")
    for p in (link, "/dev/zero", "/dev/urandom"):
        with pytest.raises(ValueError, match="it is a device"):
            Scenario.load(p)
    with pytest.raises(ValueError, match="it is a folder"):
        Scenario.load(tmp_path)
    with pytest.raises(ValueError, match="nested too deeply|cannot read scenario"):
        _load(tmp_path, "duration = 10.0\nx = " + "[" * 5000 + "]" * 5000 + "\n")
    bom = tmp_path / "bom.toml"
    bom.write_bytes(b"\xef\xbb\xbfduration = 10.0\n")
    assert Scenario.load(bom).duration == 10.0
