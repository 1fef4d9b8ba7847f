"""Hostile command lines: every one answered with a non-zero exit and a one-line reason,
never a traceback, and nothing written where nothing should be."""

import subprocess
import sys

import pytest

CASES = [
    (["launch", "--domain-id", "150"], 6, "ROS_DOMAIN_ID must be 0-101"),
    (["launch", "--rtf", "-1"], 2, "rtf must be 0"),
    (["launch", "--rtf", "nan"], 2, "rtf must be 0"),
    (["launch", "--record", "/proc/nope/x.mcap"], 2, "cannot record to /proc/nope/x.mcap"),
    (["launch", "--scenario", "fig77"], 2, "unknown scenario 'fig77' (did you mean 'fig7'?)"),
    (["launch", "--fault", "T45.bias"], 2, "give CHANNEL.KIND=VALUE"),
    (["launch", "--fault", "T99.bias=5"], 2, "fault.T99.bias is no sensor-fault parameter"),
    (["launch", "--fault", "T45.stuck=2"], 2, "stuck is switched"),
    (["launch", "--fault", "T45.bias=1e9"], 2, "fault.T45.bias=1000000000.0"),
    (["trim", "--altitude", "300", "--speed", "20", "--mass", "0"], 2, "mass = 0 is outside"),
    (["trim", "--altitude", "300", "--speed", "20", "--delta-t", "-60"], 2, "delta_T = -60 is outside -50 .. 50 K"),
    (["trim", "--altitude", "0", "--speed", "0", "--fuel", "-1"], 2, "--fuel must be positive"),
    (["trim", "--altitude", "0", "--speed", "0", "--power", "1e5", "--fuel", "0.02"], 2, "not both"),
    (["case", "--scenario", "hot_dya"], 2, "did you mean 'hot_day'"),
    (["case", "fig7", "--scenario", "hot_day"], 2, "give one of"),
    (["study", "--flight", "weight", "--out", "{tmp}/s"], 2, "flight dimensions"),
    (["study", "--design-seed", "-1", "--out", "{tmp}/s"], 2, "design seed must be >= 0"),
    (["study", "--cases", "1000000000", "--out", "{tmp}/s"], 2, "beyond 100,000"),
    (["study", "--cases", "2", "--scheduler", "nonsense", "--out", "{tmp}/s"], 2, "nonsense"),
    (["study", "--cases", "2", "--scheduler-timeout", "0", "--out", "{tmp}/s"], 2, "above 0"),
    (["train", "--scheduler-timeout", "nan"], 2, "above 0"),
    (["echo", "/adaptive/health", "--domain-id", "500"], 2, "0-101"),
    (["launch", "--model-file", "/nonexistent.npz"], 2, "no such model file"),
    (["case", "fig7", "--method", "ekf", "--model-file", "/nonexistent.npz"], 2, "for one learned method"),
    (["doctor", "--domain-id", "300"], 1, "ROS_DOMAIN_ID must be 0-101"),
    (["case", "fig7", "--seeds", "0"], 2, "must be at least 1"),
    (["case", "fig7", "--onboard", "dynamic"], 2, "invalid choice: 'dynamic'"),
    (["case", "custom", "--altitude", "nan", "--speed", "3"], 2, "altitude must be a finite number"),
    (["case", "custom", "--altitude", "100", "--speed", "3", "--health", "D_com=abc"], 2, "is not a number"),
    (["case", "custom", "--altitude", "100", "--speed", "3", "--health", "D_cmo=-0.01"], 2, "unknown health parameter"),
    (["case", "fig7", "--filter", "kalman"], 2, "unknown filter"),
    (["bench", "learning", "--repeats", "0"], 2, "must be at least 1"),
    (["bench", "engine", "--repeats", "-3"], 2, "must be at least 1"),
    (["simulate", "--scenario", "/nonexistent.toml", "--out", "{tmp}/x.csv"], 2, "cannot read scenario"),
    (["simulate", "--scenario", "fig6", "--out", "{tmp}", "--dt", "0.05"], 2, "is a folder"),
    (["simulate", "--scenario", "fig6", "--out", "{tmp}/x.csv", "--plot", "{tmp}/x.toml"], 2,
     "a figure is written as one of"),
    (["case", "--scenario", "hot_day", "--plot", "{tmp}/f.txt"], 2, "a figure is written as one of"),
    (["train", "--out-dir", "/proc/nope", "--no-ps"], 2, "cannot write model files"),
    (["simulate", "--fuel", "/nonexistent.csv", "--hold-np", "--out", "{tmp}/x.csv"], 2, "cannot read fuel schedule"),
    (["study", "--methods", "mrr,svm", "--out", "{tmp}/s"], 2, "unknown method(s) ['svm']"),
    (["study", "--duration", "5", "--out", "{tmp}/s"], 2, "at least 12 s"),
    (["study", "--cases", "2", "--scheduler", "tcp://127.0.0.1:9", "--out", "{tmp}/s"], 2,
     "cannot reach the Dask scheduler at tcp://127.0.0.1:9"),
    # issue 33: refused before anything starts, naming the option
    (["launch", "--rtf", "5000"], 2, "real-time factor up to 1000"),
    (["launch", "--seed", "-1"], 2, "--seed must be an integer 0..2147483647"),
    (["launch", "--seed", "99999999999"], 2, "--seed must be an integer 0..2147483647"),
    (["case", "fig7", "--seed", "-1"], 2, "argument --seed: must be within 0..2147483647"),
    (["simulate", "--scenario", "fig7", "--seed", "-1", "--out", "{tmp}/x.csv"], 2, "argument --seed"),
    (["train", "--baselines", "ekf"], 2, "'ekf' is not a baseline: it is model-based"),
    (["train", "--baselines", ","], 2, "names no baseline"),
    (["train", "--tracking", "--out-dir", "/proc/x"], 2, "cannot write model files into /proc/x"),
    (["train", "--tracking", "--out-dir", "/etc/hostname/x"], 2, "cannot write model files"),
    (["trim", "--altitude", "3000", "--speed", "0", "--mass", "9979", "--delta-t", "40"], 2,
     "the rotor needs 1,180 kW of each engine, which gives at most"),
    (["case", "custom", "--altitude", "0", "--speed", "0", "--duration", "5", "--health", "D_com=-0.01"], 2,
     "needs at least 10 s"),
    (["case", "custom", "--altitude", "0", "--speed", "0", "--health", "D_com=-0.01", "D_com=-0.03"], 2,
     "--health gives D_com twice"),
    (["case", "--scenario", "/dev/zero"], 2, "it is a device"),
    (["simulate", "--scenario", "/dev/urandom", "--out", "{tmp}/x.csv"], 2, "it is a device"),
    (["launch", "--scenario", "/dev/zero"], 2, "it is a device"),
    (["case", "fig6", "--method", "mrr-level", "--model-file", "/dev/zero"], 2, "it is a device, not a model file"),
    (["echo", "/adaptive/health", "--timeout", "nan"], 2, "must be a finite number above 0"),
    (["echo", "/adaptive/health", "--timeout", "-5"], 2, "must be a finite number above 0"),
    (["echo", "/adaptive/health", "--count", "0"], 2, "must be at least 1"),
]


@pytest.mark.parametrize("args,code,message", CASES, ids=[" ".join(c[0]) for c in CASES])
def test_hostile_command_lines_get_a_reason_not_a_traceback(tmp_path, cli, args, code, message):
    rc, out, err = cli(*(a.replace("{tmp}", str(tmp_path)) for a in args))
    assert rc == code, (rc, err[-1500:])
    assert message in err + out and "Traceback" not in err + out
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_launch_does_not_replace_a_bag_without_force(tmp_path):
    """--record onto an existing bag replaced it silently (and with a bad scenario, before knowing it)."""
    bag = tmp_path / "keep.mcap"
    bag.write_bytes(b"x" * 1000)
    for args, message in ((["--scenario", "fig7"], "exists: give --force"),
                          (["--scenario", "fig7x"], "unknown scenario 'fig7x'")):
        r = subprocess.run([sys.executable, "-m", "turboshaft.cli", "launch", *args, "--record", str(bag)],
                           capture_output=True, text=True, timeout=120)
        assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr, r.stderr
        assert bag.read_bytes() == b"x" * 1000


def test_commands_do_not_overwrite_their_own_inputs(tmp_path, cli):
    """simulate --scenario s.toml --out s.toml, --fuel step.csv --out step.csv, --out x.png --plot
    x.png, replay --out m.npz --model-file m.npz: refused before anything runs, inputs intact."""
    scen = tmp_path / "s.toml"
    scen.write_text("duration = 5.0\n")
    step = tmp_path / "step.csv"
    step.write_text("time_s,wf_lb_per_hr\n0,400\n1,400\n")
    model = tmp_path / "m.npz"
    model.write_bytes(b"model")
    bag = tmp_path / "b.mcap"
    bag.write_bytes(b"bag")
    cases = [(["simulate", "--scenario", str(scen), "--out", str(scen)], "--out", scen),
             (["simulate", "--fuel", str(step), "--hold-np", "--out", str(step)], "is the input --fuel", step),
             (["simulate", "--scenario", "fig6", "--out", str(tmp_path / "x.png"), "--plot", str(tmp_path / "x.png")],
              "the same file", None),
             (["replay", str(bag), "--offline", "--out", str(model), "--model-file", str(model)], "is the input --model-file",
              model)]
    before = {p: p.read_bytes() for p in (scen, step, model, bag)}
    for args, message, _ in cases:
        rc, _out, err = cli(*args)
        assert rc == 2 and message in err, (args, err)
    assert {p: p.read_bytes() for p in before} == before
    assert not (tmp_path / "x.png").exists()


def test_a_flight_the_rotor_and_engine_cannot_fly_is_refused_before_it_runs(tmp_path, cli):
    """A climb of 300 m in 1 s ran until the rotor turned backwards (Np -2135 % in the last CSV
    row; launch showed HPP 84,700 kW); a fast descent hit the vortex ring mid-run. Both are now
    refused by simulate and launch before anything starts, the time and the powers named."""
    cases = {"climb.toml": ("duration = 20.0\n[initial]\naltitude = 100.0\n[[events]]\nt = 2.0\n"
                            "ramp = { altitude = 400.0, duration = 1.0 }\n", "the rotor needs"),
             "sink.toml": ("duration = 40.0\n[initial]\naltitude = 1000.0\n[[events]]\nt = 2.0\n"
                           "ramp = { altitude = 0.0, duration = 20.0 }\n", "vortex-ring")}
    for name, (text, message) in cases.items():
        (tmp_path / name).write_text(text)
        for args in (["simulate", "--scenario", str(tmp_path / name), "--out", str(tmp_path / "out.csv")],
                     ["launch", "--scenario", str(tmp_path / name), "--record", str(tmp_path / "b.mcap")]):
            rc, _out, err = cli(*args)
            assert rc == 2 and message in err, (args, err)
            assert not (tmp_path / "out.csv").exists() and not (tmp_path / "b.mcap").exists()


def test_a_scheduler_address_where_no_scheduler_listens_is_refused_in_seconds(tmp_path, ctrl_c_reaches_it):
    """--scheduler tcp://127.0.0.1:18080 with an HTTP server there hung over 150 s despite the
    10 s connect timeout: a server that accepts and waits is now refused within the timeout."""
    import socket
    import threading
    import time

    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(4)
    port = srv.getsockname()[1]
    held = []
    threading.Thread(target=lambda: held.append(srv.accept()), daemon=True).start()   # accepts, says nothing
    t0 = time.monotonic()
    r = subprocess.run([sys.executable, "-m", "turboshaft.cli", "study", "--cases", "2", "--scheduler",
                        f"tcp://127.0.0.1:{port}", "--scheduler-timeout", "1.5", "--out", str(tmp_path / "s")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "said nothing for 1.5 s: not a Dask scheduler" in r.stderr, r.stderr
    assert "Traceback" not in r.stderr and time.monotonic() - t0 < 30
    threading.Thread(target=lambda: held.append(srv.accept()), daemon=True).start()
    p = subprocess.Popen([sys.executable, "-m", "turboshaft.cli", "study", "--cases", "2", "--scheduler",
                          f"tcp://127.0.0.1:{port}", "--out", str(tmp_path / "s")], stderr=subprocess.PIPE, text=True,
                         preexec_fn=ctrl_c_reaches_it)
    deadline = time.monotonic() + 120
    while len(held) < 2 and time.monotonic() < deadline:     # until it is connected and waiting (a
        time.sleep(0.05)                                       # fixed sleep caught it importing, under load)
    assert len(held) == 2, "the command never connected"
    time.sleep(0.5)
    p.send_signal(2)                                            # Ctrl-C while it waits: one line, 130
    err = p.communicate(timeout=60)[1]
    srv.close()
    assert p.returncode == 130 and "interrupted" in err and "Traceback" not in err, err
    assert not (tmp_path / "s").exists()


@pytest.mark.slow
def test_a_scheduler_without_workers_is_refused_not_waited_on_forever():
    import os
    import socket
    import time

    from turboshaft.parallel.executor import DaskExecutor

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    sched = subprocess.Popen([os.path.join(os.path.dirname(sys.executable), "dask"), "scheduler", "--port", str(port),
                              "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                socket.create_connection(("127.0.0.1", port), timeout=1).close()
                break
            except OSError:
                assert time.monotonic() < deadline, "the scheduler did not start"
                time.sleep(0.3)
        said = []
        with pytest.raises(ConnectionError, match="has no worker after 3 s: start one with 'dask worker"):
            DaskExecutor(address=f"tcp://127.0.0.1:{port}", worker_timeout=3.0, log=said.append)
        assert "waiting up to 3 s" in said[0]
    finally:
        sched.terminate()
        sched.wait(timeout=30)
