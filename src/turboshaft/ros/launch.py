"""``turboshaft launch``: host, slave and recorder as separate OS processes, with a clean
environment each, on a private ROS_DOMAIN_ID; Ctrl-C/SIGTERM are forwarded; they are stopped
in order (host done -> recorder and slave interrupted), their exit codes reported, and the
result table (true against estimated health, SMC, HPP over the last 5 s) printed from the bag.

Why one file of some 550 lines: the graph's spec (:func:`node_parameters`, shared with the
colcon launch file), the checks before a launch (:func:`_validated`), the supervisor that
starts, watches and stops the three processes (:class:`_Graph`) and the grading of the run by
its bag (:func:`_graded`): one command's jobs, in the order it does them, each apart.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from turboshaft.ros.domain import choose_domain
from turboshaft.ros.environment import inspect_hint, ros_child_env
from turboshaft.ros.topics import normalize_namespace
from turboshaft.signals import FRAME_DT


def rss_mib(pid: int) -> float:
    """Resident memory of a process [MiB] from /proc (NaN where unavailable)."""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return float("nan")


#: in lockstep with a recorder, the host stays within this many frames of it (the writers keep
#: 100 frames of history, so a slower recorder still gets every one)
RECORDER_LAG = 20
#: exit codes of ``turboshaft launch`` (and ``demo``) by outcome
EXIT_CODES = {"ok": 0, "child-failed": 3, "truncated": 4, "lost-frames": 5, "domain": 6, "bad-input": 2,
              "foreign-frames": 7, "interrupted": 130}


def node_parameters(scenario, rtf, method="mrr", model_file=None, seed=None, sim_time=False,
                    record: bool = True) -> dict[str, dict]:
    """The parameters of each node of a graph, the one home of that spec: ``turboshaft launch``
    turns them into ``-p name:=value`` and the colcon launch file (ros_ws turboshaft_ros) into
    its Node actions (where the values are launch substitutions). The slave and the recorder
    follow the host's /clock with ``sim_time``; with ``record`` every node waits for the
    recorder too and the host stays within RECORDER_LAG frames of it."""
    slave = {"wait_subscribers": 2 if record else 1, "method": method, "use_sim_time": sim_time}
    if model_file is not None:
        slave["model_file"] = model_file
    host = {"scenario": scenario, "rtf": rtf, "wait_subscribers": 2 if record else 1,
            "recorder_lag": RECORDER_LAG if record else -1}
    if seed is not None:
        host["seed"] = seed
    out = {"slave": slave, "host": host}
    if record:
        out["recorder"] = {"use_sim_time": sim_time}
    return out


def engine_namespace(namespace: str, engine: int) -> str:
    """The namespace of engine ``engine``'s graph (its slave, its topics) under ``namespace``."""
    return normalize_namespace(f"{namespace.rstrip('/')}/engine{engine}")


def ros_args(params: dict, namespace: str | None = None) -> list[str]:
    """``--ros-args -p name:=value ...`` of a node's parameters (booleans as ROS spells them),
    and ``-r __ns:=NAMESPACE`` where one is given (the root: none)."""
    def text(v):
        return str(v).lower() if isinstance(v, bool) else str(v)

    ns = normalize_namespace(namespace)
    return ["--ros-args", *[a for k, v in params.items() for a in ("-p", f"{k}:={text(v)}")],
            *(["-r", f"__ns:={ns}"] if ns != "/" else [])]


def exit_code_for(exc: Exception) -> int:
    """The exit code of a launch refused before it started (a busy or invalid domain, bad input)."""
    from turboshaft.ros.domain import DomainError

    return EXIT_CODES["domain"] if isinstance(exc, DomainError) else EXIT_CODES["bad-input"]


def _die_with_parent() -> None:
    """In the child before exec: get SIGINT when the launcher dies (even by SIGKILL), so no
    node outlives it and the recorder finalizes its bag (Linux prctl PR_SET_PDEATHSIG)."""
    try:
        import ctypes

        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGINT)
    except (OSError, AttributeError):
        pass


#: node -> (its module in this package, its entry point in a colcon install tree)
NODES = {"slave": ("turboshaft.ros.slave", "adaptive_model"), "recorder": ("turboshaft.ros.recorder", "recorder"),
         "host": ("turboshaft.ros.host", "engine_plant")}
#: the ROS package whose install tree holds the entry points (ros_ws/src/turboshaft_ros)
ROS_PACKAGE = "turboshaft_ros"
#: variables a sourced colcon install tree sets, passed on to the nodes
_SOURCED = ("AMENT_PREFIX_PATH", "CMAKE_PREFIX_PATH", "COLCON_PREFIX_PATH", "PYTHONPATH", "LD_LIBRARY_PATH", "PATH")


def sourced_env(install_base: Path) -> dict[str, str]:
    """The variables ``source INSTALL_BASE/setup.bash`` sets (run in bash, read back)."""
    setup = install_base / "setup.bash"
    if not setup.is_file():
        raise ValueError(f"{install_base} is not a colcon install tree (no setup.bash; run `make colcon`)")
    out = subprocess.run(["bash", "-c", f'source "{setup}" >/dev/null && env -0'], capture_output=True, timeout=60)
    if out.returncode != 0:
        raise ValueError(f"sourcing {setup} failed: {out.stderr.decode(errors='replace')[-300:]}")
    env = dict(kv.split("=", 1) for kv in out.stdout.decode().split("\0") if "=" in kv)
    return {k: env[k] for k in _SOURCED if k in env}


def command(name: str, args: list[str], install_base: Path | None = None) -> list[str]:
    """The command line of node ``name``: ``python -m MODULE`` of this package, or the entry
    point installed by ``colcon build`` under ``install_base``."""
    module, entry = NODES[name]
    if install_base is None:
        return [sys.executable, "-m", module, *args]
    exe = install_base / ROS_PACKAGE / "lib" / ROS_PACKAGE / entry
    if not exe.is_file():
        raise ValueError(f"no entry point {exe}: build ros_ws with colcon first (`make colcon`)")
    return [str(exe), *args]


def _start(cmd: list[str], env: dict, log_dir: Path, name: str) -> subprocess.Popen:
    out = open(log_dir / f"{name}.log", "w")
    return subprocess.Popen(cmd, env=env, stdout=out, stderr=subprocess.STDOUT, preexec_fn=_die_with_parent)


def _last_line(path: Path) -> str:
    """The last non-empty line of a child's log (its reason, usually)."""
    try:
        lines = [ln.strip() for ln in path.read_text(errors="replace").splitlines() if ln.strip()]
    except OSError:
        return "no log"
    return lines[-1][-300:] if lines else "empty log"


def _expected_frames(scenario: str) -> int | None:
    try:
        from turboshaft.control.scenario import get

        return int(round(get(scenario).duration / FRAME_DT)) + 1
    except (ValueError, OSError):
        return None


#: a graph that runs longer than this [s] prints its progress (the host's simulated time) this often
PROGRESS_AFTER = 10.0


def _progress_line(host_log: Path, elapsed: float) -> str:
    """``launch: 12.3 of 40.0 s simulated (31 %), elapsed 0:10, left 0:22`` from the last
    progress line of the host's log (:data:`~turboshaft.ros.pacing.PROGRESS_MARK`); '' before it has one."""
    import re

    from turboshaft.parallel.progress import hms
    from turboshaft.ros.pacing import PROGRESS_MARK

    try:
        with open(host_log, "rb") as f:
            f.seek(0, 2)
            f.seek(max(0, f.tell() - 8192))
            tail = f.read().decode(errors="replace")
    except OSError:
        return ""
    found = re.findall(re.escape(PROGRESS_MARK) + r" ([\d.]+) of ([\d.]+) s simulated", tail)
    if not found:
        return ""
    t, total = map(float, found[-1])
    left = (total - t) * elapsed / t if t > 0 else float("nan")
    return (f"launch: {t:.1f} of {total:.1f} s simulated ({100 * t / total:3.0f} %), elapsed {hms(elapsed)}, "
            f"left {hms(left) if left == left else '?'}")


def _check_writable(target: Path, record: str) -> None:
    """A ValueError unless ``target`` is, or could be made as, a writable folder (its nearest
    existing ancestor a writable folder), without making anything."""
    p = target
    while not p.exists() and p != p.parent:
        p = p.parent
    if not p.is_dir():
        raise ValueError(f"cannot record to {record}: {p} is not a folder")
    if not os.access(p, os.W_OK | os.X_OK):
        raise ValueError(f"cannot record to {record}: {p} is not writable")


def run(scenario: str = "fig7", record: str | None = None, rtf: float = 0.0, domain_id: int | None = None,
        seed: int = 0, log_dir: str | None = None, timeout: float = 600.0, method: str = "mrr",
        recorder_args: tuple[str, ...] = (), log=print, sim_time: bool = False,
        install_base: str | Path | None = None, model_file: str | None = None, replace: bool = True,
        faults: dict[str, float] | None = None, namespace: str | None = None, engines: int = 1) -> dict:
    """Run the graph; returns its outcome (``status``: ok, child-failed, truncated, lost-frames,
    foreign-frames, interrupted; ``exit_code`` by :data:`EXIT_CODES`; ``reason``), the children's
    exit codes and command lines, their memory and, with ``record``, the result table from the
    bag. An invalid or busy domain raises :class:`~turboshaft.ros.domain.DomainError`; any other
    input that cannot run (an ``rtf``, a seed, a scenario, a model file, a folder to record to)
    a ValueError, before anything is started.

    ``sim_time``: the slave and the recorder run with ``use_sim_time`` (their stamps and log
    times follow the host's /clock). ``install_base``: run the entry points of a colcon
    install tree (``colcon build`` of ros_ws), in the environment its setup.bash makes,
    instead of this package's modules. ``replace`` False refuses an existing ``record``. ``faults``:
    sensor faults the host starts with, by its parameters (``{"fault.T45.bias": 5.0}``: what
    ``ros2 param set`` would set at run time). ``namespace``: every node in it (``/engine1``: the
    topics ``/engine1/engine/measurements`` and so on, :mod:`turboshaft.ros.topics`). ``engines``
    2: the host flies both engines of the rotor (:mod:`turboshaft.twin`), one slave for each under
    ``engine1`` and ``engine2`` of the namespace, one recorder for both; ``results`` is then the
    table of each engine, by its namespace."""
    ns = normalize_namespace(namespace)
    if engines not in (1, 2):
        raise ValueError(f"engines must be 1 or 2, got {engines!r}")
    model_file, target = _validated(scenario, record, rtf, seed, timeout, method, model_file, replace)
    faults = _checked_faults(faults or {})
    domain_id = choose_domain(domain_id, log=log)     # verified free: two graphs on one domain mix data
    if target is not None:
        try:
            target.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise ValueError(f"cannot record to {record}: {exc.strerror or exc}") from None
    logs, env, install_base = _environment(domain_id, log_dir, install_base)
    params = node_parameters(scenario, float(rtf), method, model_file, seed, bool(sim_time), record=bool(record))
    params["host"].update(faults)
    if engines == 1:
        cmds = {"slave": command("slave", ros_args(params["slave"], ns), install_base)}
    else:
        params["host"]["engines"] = engines
        cmds = {f"slave{i}": command("slave", ros_args(params["slave"], engine_namespace(ns, i)), install_base)
                for i in range(1, engines + 1)}
    if record:
        twin = ["--namespaces", *(engine_namespace(ns, i) for i in range(1, engines + 1))] if engines > 1 else []
        cmds["recorder"] = command("recorder", [record, *recorder_args, *twin, *ros_args(params["recorder"], ns)],
                                   install_base)
    cmds["host"] = command("host", ros_args(params["host"], ns), install_base)
    graph = _Graph(cmds, env, logs, log)
    status, reason = graph.run(timeout, f"on ROS_DOMAIN_ID={domain_id}" + (f" in namespace {ns}" if ns != "/" else ""))
    out = {"domain_id": domain_id, "exit_codes": graph.codes, "commands": {n: p.args for n, p in graph.procs.items()},
           "wall_s": graph.wall_s, "logs": str(logs), "interrupted": graph.interrupted, "peak_rss_mib": graph.peak,
           "rss_series_mib": graph.series}
    if record:
        status, reason = _graded(record, scenario, status, reason, out, log)
    out.update(status=status, reason=reason, exit_code=EXIT_CODES[status])
    return out


def _validated(scenario: str, record: str | None, rtf, seed, timeout: float, method: str, model_file,
               replace: bool) -> tuple[str | None, Path | None]:
    """What the launcher can check, checked before it starts anything (a bad scenario was a child
    failure, exit 3, with the reason only in the host's log): a ValueError naming what is wrong.
    Returns the model file's absolute path (or None) and the folder to record into (or None)."""
    import math

    from turboshaft.control.scenario import get
    from turboshaft.estimation.registry import method as registered
    from turboshaft.estimation.registry import missing_model_file
    from turboshaft.learning import load_model
    from turboshaft.plant import preflight
    from turboshaft.ros.host_parameters import RTF_RANGE
    from turboshaft.sensors import SEED_RANGE

    if not (isinstance(rtf, (int, float)) and math.isfinite(rtf) and RTF_RANGE[0] <= rtf <= RTF_RANGE[1]):
        raise ValueError(f"rtf must be 0 (lockstep) or a real-time factor up to {RTF_RANGE[1]:g} (the host's), "
                         f"got {rtf!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or not SEED_RANGE[0] <= seed <= SEED_RANGE[1]:
        raise ValueError(f"--seed must be an integer {SEED_RANGE[0]}..{SEED_RANGE[1]} (the host's), got {seed!r}")
    if not (math.isfinite(timeout) and timeout > 0):
        raise ValueError(f"timeout must be a positive number of seconds, got {timeout!r}")
    preflight(get(scenario))                    # the file, its values, and what the rotor and engine can fly
    if registered(method).kind == "baseline" and model_file is None:
        raise ValueError(missing_model_file(method))
    if model_file is not None:
        model_file = str(Path(model_file).resolve())
        load_model(model_file)                  # a ModelFileError (a ValueError) names what is wrong
    if record and not replace and Path(record).exists():
        raise ValueError(f"{record} exists: give --force to replace it, or another name (nothing was started)")
    target = None
    if record:
        # checked now, made only once the domain is chosen: a signal during the probe leaves nothing
        target = Path(record) if Path(record).suffix != ".mcap" else Path(record).parent
        _check_writable(target, record)
    return model_file, target


def _checked_faults(faults: dict) -> dict[str, float]:
    """The host's fault parameters, checked as the host checks them (a ValueError naming the bad one)."""
    from turboshaft.ros.host_parameters import FAULT_PARAMS, fault_of

    out = {}
    for name, value in faults.items():
        if name not in FAULT_PARAMS:
            raise ValueError(f"{name} is no sensor-fault parameter of the host (fault.<channel>.<kind>, e.g. "
                             "fault.T45.bias)")
        try:
            fault_of(name, float(value))
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{name}={value!r}: {exc}") from None
        out[name] = float(value)
    return out


def _environment(domain_id: int, log_dir: str | None, install_base) -> tuple[Path, dict, Path | None]:
    """The nodes' log folder — where asked (``log_dir``, $ROS_LOG_DIR: make sets build/ros_log),
    else the user's cache, never a build/ folder in whatever directory the command runs from —
    their environment, and the colcon install tree's absolute path (or None)."""
    from turboshaft.fileio import cache_dir

    logs = Path(log_dir or os.environ.get("ROS_LOG_DIR") or cache_dir() / "ros_log") / f"launch-{os.getpid()}"
    logs.mkdir(parents=True, exist_ok=True)
    extra = {"ROS_LOG_DIR": str(logs)}
    if install_base is not None:
        install_base = Path(install_base).resolve()
        extra.update(sourced_env(install_base))
    return logs, ros_child_env(domain_id, extra=extra), install_base


class _Graph:
    """The three processes' life: started in order (slave, recorder, host), watched while the
    host runs (a child that dies, the timeout, a signal forwarded to them all), their resident
    memory sampled, then stopped in order (host done -> recorder and slave interrupted)."""

    def __init__(self, cmds: dict[str, list[str]], env: dict, logs: Path, log):
        self.cmds, self.env, self.logs, self.log = cmds, env, logs, log
        self.procs: dict[str, subprocess.Popen] = {}
        self.interrupted = False
        self.peak = dict.fromkeys(cmds, 0.0)
        self.series: dict[str, list[tuple[float, float]]] = {n: [] for n in cmds}
        self.codes: dict[str, int] = {}
        self.wall_s = 0.0

    def _forward(self, signum, _frame) -> None:
        self.interrupted = True
        for p in self.procs.values():
            if p.poll() is None:
                p.send_signal(signal.SIGINT)

    def run(self, timeout: float, where: str) -> tuple[str, str]:
        """Start, watch and stop the graph; (status, reason) as far as the processes tell."""
        old = {s: signal.signal(s, self._forward) for s in (signal.SIGINT, signal.SIGTERM)}
        t0 = time.monotonic()
        try:
            for name, cmd in self.cmds.items():
                self.procs[name] = _start(cmd, self.env, self.logs, name)
            slaves = sum(n.startswith("slave") for n in self.cmds)
            self.log(f"launched host, {'slave' if slaves == 1 else f'{slaves} slaves'}"
                     f"{', recorder' if 'recorder' in self.cmds else ''} {where} "
                     f"(logs in {self.logs}); {inspect_hint(self.env)}")
            status, reason = self._watch(t0, timeout)
            self._stop(status)
        finally:
            for s_, h in old.items():
                signal.signal(s_, h)
            for p in self.procs.values():
                if p.poll() is None:
                    p.kill()
                    p.wait()
        self.wall_s = time.monotonic() - t0
        self.codes = {n: p.returncode for n, p in self.procs.items()}
        self.log("exit codes: " + ", ".join(f"{n} {c}" for n, c in self.codes.items()))
        if self.interrupted:
            return "interrupted", "interrupted by a signal"
        if status == "ok" and any(c != 0 for c in self.codes.values()):
            bad = [n for n, c in self.codes.items() if c != 0]
            return "child-failed", f"{', '.join(bad)} exited with code {self.codes[bad[0]]}"
        return status, reason

    def _watch(self, t0: float, timeout: float) -> tuple[str, str]:
        """Until the host exits: peak memory every 0.1 s, a sample each second; a child that
        died while the host ran, or the timeout, ends the watch with its reason."""
        next_sample, end = time.monotonic(), time.monotonic() + timeout
        next_progress = t0 + PROGRESS_AFTER
        while self.procs["host"].poll() is None:
            if time.monotonic() >= next_progress:                # a run over 10 s shows how far it is
                next_progress += PROGRESS_AFTER
                line = _progress_line(self.logs / "host.log", time.monotonic() - t0)
                if line:
                    self.log(line)
            for n, p in self.procs.items():
                self.peak[n] = max(self.peak[n], rss_mib(p.pid) if p.poll() is None else 0.0)
            if time.monotonic() >= next_sample:              # resident memory once a second
                next_sample += 1.0
                for n, p in self.procs.items():
                    if p.poll() is None:
                        self.series[n].append((time.monotonic() - t0, rss_mib(p.pid)))
            dead = [n for n, p in self.procs.items() if n != "host" and p.poll() is not None]
            if dead and not self.interrupted:
                log_file = self.logs / (dead[0] + ".log")
                reason = (f"{dead[0]} exited with code {self.procs[dead[0]].returncode} while the host was running "
                          f"({_last_line(log_file)}; its log: {log_file}); the graph was stopped")
                self.log(reason)
                return "child-failed", reason
            if time.monotonic() > end:
                reason = f"host still running after {timeout:.0f} s: the run was cut short"
                self.log(reason)
                return "truncated", reason
            time.sleep(0.1)
        return "ok", ""

    def _stop(self, status: str) -> None:
        """The host interrupted if it still runs (else 0.5 s for the recorder to take its last
        messages, which the host's end waited to be acknowledged: turboshaft.ros.lifecycle),
        then the recorder and the slaves together; each given 10 s before it is killed (one
        after the other, the slave's end waited for the recorder's: 0.8 s a run)."""
        host = self.procs["host"]
        if host.poll() is None:
            host.send_signal(signal.SIGINT)
        elif status == "ok":
            time.sleep(0.5)
        _ended(host)
        rest = [p for name, p in self.procs.items() if name != "host" and p.poll() is None]
        for p in rest:
            p.send_signal(signal.SIGINT)
        for p in rest:
            _ended(p)


def _ended(p: subprocess.Popen, timeout: float = 10.0) -> None:
    """Wait for ``p`` to end, killing it after ``timeout`` [s]."""
    try:
        p.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        p.wait()


def _graded(record: str, scenario: str, status: str, reason: str, out: dict, log) -> tuple[str, str]:
    """The run graded by its bag: the result table into ``out`` (``results``; ``recovered_bag``
    when the bag was not finalized and was recovered), and the status and reason: lost-frames
    (frames without an estimate, fewer frames than the scenario has, no bag), foreign-frames
    (messages at no frame of the host), or what the processes said."""
    from turboshaft.ros.results import bag_namespaces, results_from_bag

    path = Path(record)
    if path.is_dir():                       # a rosbag2 bag directory
        path = path / f"{path.name}_0.mcap"
    if not path.is_file():
        return ("lost-frames", f"no bag was written at {path}") if status == "ok" else (status, reason)
    path = _recovered(path, out, log)
    expected = _expected_frames(scenario)
    try:
        spaces = bag_namespaces(str(path))
        if len(spaces) > 1:               # a twin: each engine's table, by its namespace
            out["results"] = {ns: results_from_bag(str(path), expected_frames=expected, namespace=ns)
                              for ns in spaces}
        else:
            out["results"] = results_from_bag(str(path), expected_frames=expected)
    except Exception as exc:  # a damaged bag must not hide the outcome
        return (status if status != "ok" else "child-failed",
                reason or f"the bag {path} cannot be read: {type(exc).__name__}: {exc}")
    if status != "ok":
        return status, reason
    tables = out["results"] if len(spaces) > 1 else {"": out["results"]}
    for ns, r in tables.items():
        status, why = _grade(r, expected)
        if status != "ok":
            return status, (f"{ns}: " if ns else "") + why
    return "ok", reason


def _grade(r: dict, expected: int | None) -> tuple[str, str]:
    """One graph's result table graded: ok, lost-frames or foreign-frames, and why."""
    lost = r.get("missing_estimates", 0)
    short = expected is not None and r.get("frames_state", 0) < expected
    if lost or short or "error" in r:
        return "lost-frames", "; ".join(x for x in (
            f"{lost} frame(s) without an estimate" if lost else "",
            f"{r.get('frames_state', 0)} of {expected} frames recorded" if short else "", r.get("error", "")) if x)
    alien = {t: n for t, n in r.get("foreign", {}).items() if n}
    if alien:
        # the figures leave them out, but frames that were not the host's reached the slave and
        # moved its filter: the estimates are not the run's alone
        return "foreign-frames", ("messages at no frame of the host (another publisher on the domain?): "
                                  + ", ".join(f"{t} {n}" for t, n in alien.items()))
    return "ok", ""


def _recovered(path: Path, out: dict, log) -> Path:
    """The bag to read: ``path`` if finalized, else (the recorder died) a recovered copy beside
    it or, that disk full or read-only, in the cache folder — said where (``out['recovered_bag']``)."""
    from turboshaft.fileio import OutputError, cache_dir
    from turboshaft.ros.bag import is_finalized, recover

    if is_finalized(path):
        return path
    for fixed in (path.with_name(path.stem + ".recovered.mcap"),
                  cache_dir() / "recovered" / f"{path.stem}-{os.getpid()}.recovered.mcap"):
        try:
            recover(path, fixed, log=log)
        except OutputError as exc:
            log(f"the bag {path} could not be recovered into {fixed}: {exc}")
            continue
        except Exception as exc:
            log(f"the bag {path} was not finalized and could not be recovered: {exc}")
            return path
        log(f"the bag {path} was not finalized (recorder killed? disk full?); results from {fixed}")
        out["recovered_bag"] = str(fixed)
        return fixed
    return path


#: the roles ``launch --only`` runs alone, for a partner started elsewhere
ROLES = ("slave", "host")


def run_one(role: str, scenario: str = "fig7", rtf: float = 0.0, domain_id: int | None = None, seed: int = 0,
            method: str = "mrr", model_file: str | None = None, sim_time: bool = False,
            install_base: str | Path | None = None, faults: dict[str, float] | None = None, log=print,
            namespace: str | None = None) -> int:
    """One node of the graph alone, in the foreground (its log on this terminal), for a partner
    started elsewhere: the slave for a host, a replay or an external driver (it runs until
    Ctrl-C); the host for a slave (it runs its scenario and exits). The slave takes a free domain
    (the one given, checked free, or one chosen); the host joins the domain given, where its
    slave is expected (none given: a free one, said); ``namespace``: the node in it. Returns the
    node's exit code."""
    from turboshaft.ros.domain import validate
    from turboshaft.ros.topics import MEASUREMENTS, namespaced

    ns = normalize_namespace(namespace)
    nsarg = f" --namespace {ns}" if ns != "/" else ""
    if role not in ROLES:
        raise ValueError(f"--only takes one of {', '.join(ROLES)}, got {role!r}")
    model_file, _ = _validated(scenario, None, rtf, seed, 600.0, method, model_file, True)
    faults = _checked_faults(faults or {})
    if role == "host" and domain_id is not None:
        domain_id = validate(domain_id)        # joins its slave there: a busy domain is the point
    else:
        domain_id = choose_domain(domain_id, log=log)
    logs, env, install_base = _environment(domain_id, None, install_base)
    params = node_parameters(scenario, float(rtf), method, model_file, seed, bool(sim_time), record=False)
    if role == "slave":
        params["slave"]["wait_subscribers"] = 0
        log(f"the slave adaptive_model on ROS_DOMAIN_ID={domain_id}, estimating with {method}; it answers "
            f"every frame on {namespaced(ns, MEASUREMENTS)} (Ctrl-C stops it). In another terminal:\n"
            f"  turboshaft launch --only host --domain-id {domain_id}{nsarg} --scenario {scenario} --rtf 1\n"
            f"  turboshaft replay BAG --domain-id {domain_id}")
    else:
        params["host"].update(faults)
        log(f"the host engine_plant on ROS_DOMAIN_ID={domain_id}, flying {scenario} at rtf {rtf:g}; it starts "
            f"once a slave subscribes (turboshaft launch --only slave --domain-id {domain_id}{nsarg} in another terminal)")
    cmd = command(role, ros_args(params[role], ns), install_base)
    proc = subprocess.Popen(cmd, env=env, preexec_fn=_die_with_parent)

    def forward(signum, _frame):
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)

    old = {s: signal.signal(s, forward) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        code = proc.wait()
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    log(f"{role} exited with code {code}")
    return code
