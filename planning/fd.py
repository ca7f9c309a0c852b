"""Run Fast Downward (the planner inside the up-fast-downward wheel) and return a value.

Two ways to call it, same result type:
- `fast` (the default): translate in this process with the translator's own modules
  (under a lock: its options are a module global and it prints to stdout, which is
  captured into the log), then run the compiled `downward` binary on the SAS file.
  This skips the driver's two interpreter start-ups: measured median of 7 calls on
  a 5-object task, 51 ms against 154 ms through the driver (same plan). The
  translator then runs without its own CPU/memory limits (it is fast for these
  tasks: 15-40 ms); use `driver` for untrusted, huge inputs.
- `driver`: `python fast-downward.py` with its own `--overall-time-limit` and
  `--overall-memory-limit`; needed for portfolios (`alias=` configs).
Both run the search in a private temporary directory per call, in a new process
group with CPU-time and address-space limits (`resource.prlimit` on the child right
after it is spawned, so `subprocess` can vfork), under our own
wall-clock timeout that kills the whole group. The directory is polled while the
search runs, so every anytime plan (`plan.1`, `plan.2`, ...) gets the time it
appeared. Exit codes follow the driver's table: 0 solved, 10/11/12 unsolvable (12:
an incomplete search gave up), 22/24 memory, 23 time, 30-37 errors; a run that
wrote plans is SOLVED whatever its code (the anytime `lama` exits 23).

User PDDL (`isolate=True`) is translated inside the limited child process too
(`planning.fd_child`: translate, then exec the search), so a huge or hostile
input cannot exhaust this process. A portfolio translates once for all its
searches (`translate_isolated`, a limited child that only translates) and hands
each search the SAS file (`run_planner(..., sas=PATH)`): two translators at once
on two loaded cores took twice the wall time of one (an IPC folding task: 4.8 s
of translation alone, 8 s for each of two at once).

The planner log is copied into `log_dir` when given (`RunResult.log_path`);
otherwise an unsolved run quotes the log's last lines in its reason. The private
temporary folder (`planning.tempdirs`) is removed on every path, and stale ones
of killed runs are swept at the first call.
"""

from __future__ import annotations

import contextlib
import enum
import importlib.util
import io
import logging
import os
import re
import resource
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from domains import interrupts
from domains.errors import PlanningError
from planning.configs import PlannerConfig
from planning.fd_child import translate
from planning.plan import GroundAction, parse_plan_file
from planning.tempdirs import planner_dir, sweep_stale


class PlanStatus(enum.Enum):
    """Outcome of a planner call."""

    SOLVED = "SOLVED"
    UNSOLVABLE = "UNSOLVABLE"
    TIMEOUT = "TIMEOUT"
    MEMOUT = "MEMOUT"
    ERROR = "ERROR"


EXIT_CODES: dict[int, tuple[PlanStatus, str]] = {
    0: (PlanStatus.SOLVED, "solved"),
    1: (PlanStatus.ERROR, "planner crashed"),
    10: (PlanStatus.UNSOLVABLE, "translator proved the task unsolvable"),
    11: (PlanStatus.UNSOLVABLE, "search proved the task unsolvable"),
    12: (PlanStatus.UNSOLVABLE, "incomplete search found no plan (not a proof)"),
    20: (PlanStatus.MEMOUT, "translator out of memory"),
    21: (PlanStatus.TIMEOUT, "translator out of time"),
    22: (PlanStatus.MEMOUT, "search out of memory"),
    23: (PlanStatus.TIMEOUT, "search out of time"),
    24: (PlanStatus.MEMOUT, "search out of time and memory"),
    30: (PlanStatus.ERROR, "translator critical error"),
    31: (PlanStatus.ERROR, "translator input error"),
    32: (PlanStatus.ERROR, "search critical error"),
    33: (PlanStatus.ERROR, "search input error"),
    34: (PlanStatus.ERROR, "search unsupported feature"),
    35: (PlanStatus.ERROR, "driver critical error"),
    36: (PlanStatus.ERROR, "driver input error"),
    37: (PlanStatus.ERROR, "driver unsupported feature"),
}

_TRANSLATE_LOCK = threading.Lock()
_log = logging.getLogger(__name__)


@dataclass(frozen=True)
class FoundPlan:
    """One plan file the planner wrote, with the time (s since the call began) it appeared."""

    actions: tuple[GroundAction, ...]
    reported_cost: int | None
    time_s: float


@dataclass(frozen=True)
class RunResult:
    """What one planner call produced."""

    status: PlanStatus
    plans: tuple[FoundPlan, ...]
    exit_code: int | None
    planning_time_s: float
    reason: str
    log_path: Path | None
    translate_time_s: float = 0.0
    mode: str = "fast"

    @property
    def best(self) -> FoundPlan | None:
        """The last (cheapest) plan, or None."""
        return self.plans[-1] if self.plans else None


@dataclass(frozen=True)
class Planner:
    """Where the wheel's planner lives."""

    driver: Path
    downward: Path


@cache
def locate_planner() -> Planner:
    """Find fast-downward.py and the downward binary without importing up_fast_downward."""
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        raise PlanningError("up-fast-downward is not installed (pip install up-fast-downward)")
    root = Path(next(iter(spec.submodule_search_locations))) / "downward"
    planner = Planner(root / "fast-downward.py", root / "builds" / "release" / "bin" / "downward")
    for path in (planner.driver, planner.downward):
        if not path.exists():
            raise PlanningError(f"the up-fast-downward wheel lacks {path}")
    return planner


def _limit(pid: int, cpu_s: int, memory_mb: int) -> None:
    """Set the child's CPU-time and address-space limits (`prlimit`, right after it was
    spawned: a `preexec_fn` would make `subprocess` fork this whole process, with its
    physics and knowledge base, instead of vfork-ing it, ~3 ms more per planner call)."""
    mem = memory_mb * 1024 * 1024
    with contextlib.suppress(ProcessLookupError):  # gone already (it can only have exited)
        resource.prlimit(pid, resource.RLIMIT_CPU, (cpu_s, cpu_s + 1))
        resource.prlimit(pid, resource.RLIMIT_AS, (mem, mem))


class _ExitWait:
    """`wait(timeout_s)`: True once the child has exited (and is reaped). On Linux it
    blocks on a pidfd, so the exit wakes it at once; elsewhere `Popen.wait` with a
    timeout, which sleeps in steps while it polls."""

    def __init__(self, proc: subprocess.Popen[bytes]) -> None:
        self.proc = proc
        self.pidfd: int | None = None
        self.poller: select.poll | None = None
        with contextlib.suppress(AttributeError, OSError):
            self.pidfd = os.pidfd_open(proc.pid)
            self.poller = select.poll()
            self.poller.register(self.pidfd, select.POLLIN)

    def wait(self, timeout_s: float) -> bool:
        if self.poller is None:
            try:
                self.proc.wait(timeout=timeout_s)
            except subprocess.TimeoutExpired:
                return False
            return True
        if not self.poller.poll(max(1, round(timeout_s * 1000))):
            return False
        self.proc.wait()
        return True

    def close(self) -> None:
        if self.pidfd is not None:
            os.close(self.pidfd)
            self.pidfd = None


def translate_in_process(domain: Path, problem: Path, sas_file: Path) -> tuple[int, str]:
    """Run FD's translator here; returns (exit code as the driver would give it, its output)."""
    out = io.StringIO()
    with _TRANSLATE_LOCK, contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
        code = translate(str(domain), str(problem), str(sas_file))
    return code, out.getvalue()


_PLAN_FILE = re.compile(r"^plan(\.\d+)?$")


def _collect(workdir: Path, seen: dict[Path, float], start: float) -> None:
    for path in sorted(workdir.glob("plan*"), key=_plan_order):
        if path not in seen and _PLAN_FILE.match(path.name):
            seen[path] = time.perf_counter() - start


def _plan_order(path: Path) -> int:
    suffix = path.name.partition(".")[2]
    return int(suffix) if suffix.isdigit() else 0


def _watch(cmd: list[str], workdir: Path, log, stdin, wall_s: float, cpu_s: int,
           memory_mb: int, start: float) -> tuple[int | None, bool, dict[Path, float]]:
    """Run `cmd`, polling for plan files; kill the group at the wall-clock deadline."""
    seen: dict[Path, float] = {}
    deadline = start + wall_s
    killed = False
    proc: subprocess.Popen[bytes] | None = None
    waiter: _ExitWait | None = None
    try:
        # A signal inside fork/exec would leave a child nobody waits for: held until
        # `proc` is known, then raised (Ctrl-C kills the planner's group below).
        with interrupts.deferred():
            proc = subprocess.Popen(cmd, cwd=workdir, stdin=stdin, stdout=log,
                                    stderr=subprocess.STDOUT, start_new_session=True)
            _limit(proc.pid, cpu_s, memory_mb)
        waiter = _ExitWait(proc)
        while True:
            interrupts.raise_pending()  # a signal recorded where it could not raise
            if waiter.wait(0.005):
                break
            _collect(workdir, seen, start)
            if time.perf_counter() > deadline:
                _kill_group(proc)
                killed = True
                break
    except BaseException:
        if proc is not None:
            _kill_group(proc)
        raise
    finally:
        if waiter is not None:
            waiter.close()
    _collect(workdir, seen, start)
    return proc.returncode, killed, seen


def _kill_group(proc: subprocess.Popen[bytes]) -> None:
    """SIGKILL the planner's process group and reap it."""
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()


def _executable(name: str) -> str:
    """The planner program as an absolute path (the command runs in a private folder)."""
    found = shutil.which(name)
    if found is None:
        raise PlanningError(f"planner command {name!r} not found or not executable")
    return str(Path(found).resolve()) if "/" in name else found


def _fill(arg: str, values: dict[str, str]) -> str:
    for key, value in values.items():
        arg = arg.replace(key, value)
    return arg


def _fast_cmd(planner: Planner, config: PlannerConfig, workdir: Path) -> list[str]:
    return [str(planner.downward), *config.search, "--internal-plan-file", str(workdir / "plan")]


@dataclass(frozen=True)
class Translation:
    """The outcome of translating a task in a limited child (`translate_isolated`)."""

    sas: Path | None  # the SAS file, None when translation failed
    result: RunResult  # SOLVED-less: status/reason of a failure, else the time it took


def translate_isolated(domain: Path, problem: Path, workdir: Path, *, time_limit_s: float,
                       memory_limit_mb: int = 2048, log_dir: Path | None = None) -> Translation:
    """Translate `domain`/`problem` into `workdir`/output.sas in a limited child process
    (the same limits as a search); `result.planning_time_s` is the wall time it took.
    A failure (input error, time, memory) is a `Translation` without `sas`."""
    start = time.perf_counter()
    sas = workdir / "output.sas"
    log_file = workdir / "translate.log"
    dom, prob = str(Path(domain).resolve()), str(Path(problem).resolve())
    cmd = [sys.executable, "-m", "planning.fd_child", dom, prob, str(sas)]
    with open(log_file, "w") as log:
        exit_code, killed, _ = _watch(cmd, workdir, log, subprocess.DEVNULL, time_limit_s,
                                      max(1, int(time_limit_s + 1)), memory_limit_mb, start)
    elapsed = time.perf_counter() - start
    log_path = _keep_log(log_file, log_dir, "translate-")
    if exit_code == 0 and not killed and sas.is_file():
        return Translation(sas, RunResult(PlanStatus.SOLVED, (), 0, elapsed, "", log_path,
                                          elapsed, "isolated"))
    status, reason = _status(exit_code, killed, ())
    if killed:
        reason = "wall-clock limit reached while translating"
    return Translation(None, RunResult(status, (), exit_code, elapsed,
                                       f"{reason}; translator log ends: {log_tail(log_file)}",
                                       log_path, elapsed, "isolated"))


def run_planner(domain: Path, problem: Path, config: PlannerConfig, *, time_limit_s: float = 10.0,
                memory_limit_mb: int = 2048, log_dir: Path | None = None,
                mode: str = "fast", isolate: bool = False, sas: Path | None = None) -> RunResult:
    """Plan `problem` with `config`; every outcome but misuse is a `RunResult` value.

    `isolate` (user PDDL): the translator runs inside the limited child process
    together with the search (`planning.fd_child`), not in this process. `sas`: the
    task is translated already (`translate_isolated`), only the search runs."""
    if mode not in ("fast", "driver"):
        raise PlanningError(f"unknown planner mode {mode!r} (fast, driver)")
    if config.members:
        raise PlanningError(f"planner config {config.name} is a portfolio: it plans PDDL files "
                            "(plan --domain/--problem, planning.pipeline.plan_files)")
    if config.then:
        raise PlanningError(f"planner config {config.name} goes on with {config.then}: it runs "
                            "through planning.pipeline.plan_files (plan --domain/--problem)")
    if config.native:
        raise PlanningError(f"planner config {config.name} is an in-process search: it plans "
                            "PDDL files (plan --domain/--problem, planning.pipeline.plan_files)")
    if config.command and config.alias:
        raise PlanningError(f"planner config {config.name}: command and alias exclude each other")
    if time_limit_s <= 0:
        raise PlanningError(f"time limit must be positive, got {time_limit_s}")
    for path in (domain, problem):
        if not Path(path).is_file():
            raise PlanningError(f"PDDL file not found: {path}")
    if config.alias:
        mode = "driver"
    if config.command:
        mode = "command"
    planner = locate_planner()
    sweep_stale()
    start = time.perf_counter()
    workdir = planner_dir("run")
    log_file = workdir / "planner.log"
    translate_s = 0.0
    dom, prob = str(Path(domain).resolve()), str(Path(problem).resolve())
    try:
        with open(log_file, "w") as log:
            cpu = max(1, int(time_limit_s + 1))
            if mode == "command":
                values = {"{domain}": dom, "{problem}": prob, "{plan}": str(workdir / "plan")}
                cmd = [_executable(config.command[0]),
                       *(_fill(arg, values) for arg in config.command[1:])]
                exit_code, killed, seen = _watch(cmd, workdir, log, subprocess.DEVNULL,
                                                 time_limit_s, cpu, memory_limit_mb, start)
            elif mode == "fast" and sas is not None:
                mode = "shared-sas"
                with open(sas) as stdin:
                    exit_code, killed, seen = _watch(_fast_cmd(planner, config, workdir),
                                                     workdir, log, stdin, time_limit_s,
                                                     cpu, memory_limit_mb, start)
            elif mode == "fast" and isolate:
                mode = "isolated"
                cmd = [sys.executable, "-m", "planning.fd_child", dom, prob,
                       str(workdir / "output.sas"), *_fast_cmd(planner, config, workdir)]
                exit_code, killed, seen = _watch(cmd, workdir, log, subprocess.DEVNULL,
                                                 time_limit_s, cpu, memory_limit_mb, start)
            elif mode == "fast":
                sas = workdir / "output.sas"
                code, output = translate_in_process(Path(dom), Path(prob), sas)
                translate_s = time.perf_counter() - start
                log.write(output)
                log.flush()
                if code != 0:
                    exit_code, killed, seen = code, False, {}
                else:
                    with open(sas) as stdin:
                        exit_code, killed, seen = _watch(_fast_cmd(planner, config, workdir),
                                                         workdir, log, stdin, time_limit_s,
                                                         cpu, memory_limit_mb, start)
            else:
                lead = ["--alias", config.alias] if config.alias else []
                cmd = [sys.executable, str(planner.driver), "--plan-file", str(workdir / "plan"),
                       "--overall-time-limit", f"{max(1, int(time_limit_s))}s",
                       "--overall-memory-limit", f"{memory_limit_mb}M", *lead, dom, prob,
                       *config.search]
                exit_code, killed, seen = _watch(cmd, workdir, log, subprocess.DEVNULL,
                                                 time_limit_s + 2, cpu + 2,
                                                 memory_limit_mb + 512, start)
        elapsed = time.perf_counter() - start
        plans = collect_plans(seen, require_cost=mode != "command" or killed)
        status, reason = _status(exit_code, killed, plans)
        log_path = _keep_log(log_file, log_dir)
        if status is not PlanStatus.SOLVED and log_path is None:
            reason = f"{reason}; planner log ends: {log_tail(log_file)}"
        return RunResult(status, plans, exit_code, elapsed, reason, log_path, translate_s, mode)
    finally:
        shutil.rmtree(workdir, ignore_errors=True)


def collect_plans(seen: dict[Path, float], require_cost: bool = True) -> tuple[FoundPlan, ...]:
    """The complete plan files among `seen` (path -> time it appeared), in plan order.
    Fast Downward's files count once their cost line is written; an external planner's
    (`require_cost=False`) count as written. A file that is no IPC plan is left out."""
    plans = []
    for path in sorted(seen, key=_plan_order):
        if not path.is_file() or path.stat().st_size == 0:
            continue
        if require_cost and not _complete(path):
            continue
        try:
            plans.append(FoundPlan(*_parsed(path), seen[path]))
        except (PlanningError, UnicodeDecodeError) as exc:
            _log.warning("%s: not a plan file: %s", path.name, exc)
    return tuple(plans)


def log_tail(log_file: Path, lines: int = 6) -> str:
    """The last non-empty lines of a planner log, joined with ' | '."""
    try:
        text = log_file.read_text(encoding="utf-8", errors="replace")
    except OSError:
        return "(no log)"
    kept = [ln.strip() for ln in text.splitlines() if ln.strip()][-lines:]
    return " | ".join(kept) or "(empty)"


def _complete(path: Path) -> bool:
    """A plan file counts once its cost line is written (a killed run may leave half a file)."""
    return "; cost =" in path.read_text(encoding="utf-8", errors="replace")


def _parsed(path: Path) -> tuple[tuple[GroundAction, ...], int | None]:
    plan = parse_plan_file(path)
    return plan.actions, plan.reported_cost


def _status(exit_code: int | None, killed: bool, plans: tuple[FoundPlan, ...]
            ) -> tuple[PlanStatus, str]:
    if plans:
        return PlanStatus.SOLVED, ""
    if killed:
        return PlanStatus.TIMEOUT, "wall-clock limit reached without a plan"
    if exit_code is not None and exit_code < 0:
        sig = -exit_code
        if sig in (signal.SIGXCPU, signal.SIGKILL):
            return PlanStatus.TIMEOUT, f"killed by signal {sig} (CPU limit)"
        return PlanStatus.ERROR, f"planner killed by signal {sig}"
    status, reason = EXIT_CODES.get(exit_code or 0, (PlanStatus.ERROR,
                                                     f"unexpected exit code {exit_code}"))
    if status is PlanStatus.SOLVED:  # exit 0 but no plan file
        return PlanStatus.ERROR, "planner exited 0 without writing a plan"
    return status, f"{reason} (exit code {exit_code})"


def _keep_log(log_file: Path, log_dir: Path | None, prefix: str = "planner-") -> Path | None:
    """Copy the log into `log_dir` when given; otherwise it goes with the temporary folder."""
    if log_dir is None:
        return None
    log_dir = Path(log_dir)
    log_dir.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(prefix=prefix, suffix=".log", dir=log_dir)
    os.close(fd)
    shutil.copyfile(log_file, name)
    return Path(name)
