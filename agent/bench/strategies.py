"""`youbot-agent bench strategies`: every strategy on identical tasks, seeds and faults.

Runs every combination task x strategy x fault profile x seed as one episode
(agent.episode, headless, no pictures) in worker processes, shows a progress bar
(done/total, ETA, running COMPLETED count), and writes into --out:

  results.csv   one row per episode with what the seeds determine: task_index, task,
                strategy, faults, seed, mode, status, goals_total, goals_achieved,
                goals_ceiling (goals still achievable after objects lost to faults),
                score (RoboCup@Work 2024 referee points), score_2016, sim_time_s,
                distance_m, actions, failed_actions, replans, plans, repairs (failures
                and mismatches handled without a replan: replans avoided), plan_changed
                (actions that differ between the old and the new remaining plan, summed
                over repairs and replans after a failure: plan stability), fault_events,
                faults_lost / _recovered / _unrecovered, recovery_rate,
                time_to_recover_s (mean sim s), fault_log (every fault as
                kind:target:outcome[+s]), message. Rows sorted by task index,
                strategy, fault level, seed. Rerunning with the same arguments reproduces this file
                byte for byte, on any backend and any number of workers
                (check with --compare A B).
  timings.csv   the same keys + wall_time_s (episode loop), setup_s (world and KB
                build), planning_time_s, rules_time_s (wall clock) and cpu_time_s
                (CPU of the worker and its Fast Downward runs for the episode: what
                an unloaded machine needs), kept apart because they differ on every run
  episodes.jsonl  every finished episode as it arrives (completion order), flushed
  summary.md    mean and 95 % CI per strategy x fault profile (bench_report)
  success_vs_faults.png, time_to_complete.png, decision_share.png

Tasks: --tasks FILE (repeatable) names a task file, one referee-box string per
line, `#` comments (a shipped name such as `bench-5` from domains/atwork/tasks/,
or a path); --task SPEC (repeatable) adds one literal task string, taken whole
(task strings contain commas and semicolons, so nothing is split). Default: the
shipped `bench-5` set (five 5-object BTT tasks on the 2015 arena). Task indexes
count from 1 in the order given (files first, then --task strings).
Strategies and fault profiles are comma-separated lists; seeds are 0..N-1
(--first-seed shifts them); every strategy sees the same seeds and, through common
random numbers, the same fault on the same logical event (sim/faults.py).
`--list-faults` lists the profiles (mixed, and per family: perception, grasp,
transport, navigation, world-change at low / moderate / high) with one line each.
A crashed episode becomes a row with status ERROR and the exception's message.
Ctrl-C: the episodes not yet started are dropped, the running ones finish (local
backend; a second Ctrl-C abandons them) and everything finished so far is
written, with summary.md marked INCOMPLETE; exit code 130.

Backends: `local` (default: a process pool, --workers processes, one episode
each at a time) or `dask` (dask.distributed; a LocalCluster of --workers
processes, or --scheduler tcp://HOST:8786 whose workers have youbot-agent
installed; `pip install 'youbot-agent[dask]'`).

examples:
  youbot-agent bench strategies --seeds 5 --faults none,moderate \\
      --strategies rules-only,replan-on-failure,retry-then-replan,give-up-after-k
  youbot-agent bench strategies --task 'BTT<initialsituation(<S1,R20>);goalsituation(<S5,R20>)>' \\
      --strategies rules-only --seeds 3 --out out/one
  youbot-agent bench strategies --backend dask --workers 2 --seeds 2
  youbot-agent bench strategies --list-faults
  youbot-agent bench strategies --compare out/run1 out/run2
  youbot-agent bench strategies --report out/bench-strategies     # re-render from CSVs
  youbot-agent bench strategies --planner-report out/bench-planner
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from agent.cli import args as types

DEFAULT_TASKS = "bench-5"
DEFAULT_OUT = Path("out/bench-strategies")
MAX_EPISODES = 100_000  # episodes in one sweep (tasks x strategies x faults x seeds)


@dataclass(frozen=True)
class EpisodeJob:
    """One episode of the sweep (picklable; runs in a worker process)."""

    task_index: int
    task: str
    strategy: str
    faults: str
    seed: int
    mode: str = "kinematic"
    budget_s: float = 900.0
    planner_config: str | None = None
    trace_dir: str | None = None  # write trace.jsonl + summary.json there when set
    # experience counts every episode starts from: ((action, place, kind, attempts, failures),)
    experience: tuple[tuple[str, str, str, int, int], ...] = ()


def run_job(job: EpisodeJob) -> dict[str, Any]:
    """Play one episode; the row of results.csv + timings.csv (an ERROR row if it raised)."""
    start, cpu_start = time.perf_counter(), _cpu_seconds()
    row: dict[str, Any] = {
        "task_index": job.task_index, "task": job.task, "strategy": job.strategy,
        "faults": job.faults, "seed": job.seed, "mode": job.mode,
    }
    try:
        from agent.episode import EpisodeConfig, run_episode
        from domains.experience import Experience

        extra = {"planner_config": job.planner_config} if job.planner_config else {}
        start_exp = Experience({(a, p, k): (n, f) for a, p, k, n, f in job.experience})
        config = EpisodeConfig(task=job.task, strategy=job.strategy, faults=job.faults,
                               seed=job.seed, mode=job.mode, budget_s=job.budget_s,
                               out=Path(job.trace_dir) if job.trace_dir else None,
                               pictures=False, experience=start_exp, **extra)
        summary = run_episode(config)
    except Exception as exc:  # a crashed episode is a result, never the end of the sweep
        row.update(error_row(job, exc))
        row.update(setup_s=round(time.perf_counter() - start, 3),
                   cpu_time_s=round(_cpu_seconds() - cpu_start, 3))
        return row
    total = time.perf_counter() - start
    row.update(status=summary.status, goals_total=summary.goals_total,
               goals_achieved=summary.goals_achieved, sim_time_s=float(summary.sim_time_s),
               distance_m=float(summary.distance_m), actions=summary.actions,
               failed_actions=summary.failed_actions, replans=summary.replans,
               plans=summary.plans, repairs=summary.repairs,
               plan_changed=summary.plan_changed, fault_events=summary.fault_events,
               goals_ceiling=summary.goals_ceiling, score=summary.score,
               score_2016=summary.score_2016, faults_lost=summary.faults_lost,
               faults_recovered=summary.faults_recovered,
               faults_unrecovered=summary.faults_unrecovered,
               recovery_rate=float(summary.recovery_rate),
               time_to_recover_s=float(summary.time_to_recover_s),
               fault_log=summary.fault_log,
               message=summary.message.replace("\n", " "),
               wall_time_s=float(summary.wall_time_s),
               setup_s=round(max(total - summary.wall_time_s, 0.0), 3),
               planning_time_s=float(summary.planning_time_s),
               rules_time_s=float(summary.rules_time_s),
               cpu_time_s=round(_cpu_seconds() - cpu_start, 3),
               experience=summary.experience)
    return row


def _cpu_seconds() -> float:
    """CPU seconds of this process and its finished children (the Fast Downward runs)."""
    import resource

    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def error_row(job: EpisodeJob, exc: BaseException) -> dict[str, Any]:
    """The row of a job whose worker failed outside `run_job` (e.g. the process died)."""
    return {"task_index": job.task_index, "task": job.task, "strategy": job.strategy,
            "faults": job.faults, "seed": job.seed, "mode": job.mode, "status": "ERROR",
            "goals_total": 0, "goals_achieved": 0, "sim_time_s": 0.0, "distance_m": 0.0,
            "actions": 0, "failed_actions": 0, "replans": 0, "plans": 0, "repairs": 0,
            "plan_changed": 0, "fault_events": 0,
            "goals_ceiling": 0, "score": 0, "score_2016": 0, "faults_lost": 0,
            "faults_recovered": 0, "faults_unrecovered": 0, "recovery_rate": math.nan,
            "time_to_recover_s": math.nan, "fault_log": "",
            "message": f"{type(exc).__name__}: {exc}".replace("\n", " "),
            "wall_time_s": 0.0, "setup_s": 0.0, "planning_time_s": 0.0, "rules_time_s": 0.0,
            "cpu_time_s": 0.0}


# ---- arguments ----
def _csv_list(text: str) -> list[str]:
    items = [t.strip() for t in text.split(",") if t.strip()]
    if not items:
        raise argparse.ArgumentTypeError(f"expected a comma-separated list, got {text!r}")
    return items


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `bench strategies` (the module docstring is the --help text)."""
    parser.description = __doc__
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.add_argument("--tasks", action="append", metavar="FILE", default=None,
                        help=f"task file: one task string per line (shipped name, e.g. "
                             f"{DEFAULT_TASKS}, or a path); repeatable")
    parser.add_argument("--task", action="append", metavar="SPEC", default=None,
                        help="one literal task string, taken whole; repeatable")
    parser.add_argument("--strategies", type=_csv_list, default=None, metavar="A,B",
                        help="comma-separated strategy names (default: every registered)")
    parser.add_argument("--faults", type=_csv_list, default=["none"], metavar="P,Q",
                        help="comma-separated fault profiles of sim/faults.yaml "
                             "(default: none)")
    parser.add_argument("--seeds", type=types.positive_int, default=3, metavar="N",
                        help="seeds per combination: FIRST..FIRST+N-1 (default 3)")
    parser.add_argument("--first-seed", type=types.seed, default=0, metavar="FIRST")
    parser.add_argument("--mode", choices=("kinematic", "dynamic"), default="kinematic",
                        help="physics fidelity (default kinematic)")
    parser.add_argument("--workers", type=types.positive_int, default=os.cpu_count() or 1,
                        metavar="K", help="worker processes (default: os.cpu_count())")
    parser.add_argument("--backend", default="local", help="local (default) or dask")
    parser.add_argument("--scheduler", default=None, metavar="ADDR",
                        help="dask scheduler address (default: a LocalCluster)")
    parser.add_argument("--out", type=types.path, default=DEFAULT_OUT, metavar="DIR",
                        help=f"output folder (default {DEFAULT_OUT})")
    parser.add_argument("--budget", type=types.seconds, default=900.0, metavar="S",
                        help="sim-time budget per episode in seconds (default 900)")
    parser.add_argument("--planner-config", default=None, metavar="NAME",
                        help="planner configuration for the planner strategies")
    parser.add_argument("--experience", type=types.path, default=None, metavar="FILE",
                        help="experience file (JSON): every episode starts from its counts; "
                             "the sweep's counts are added and saved at the end (created if "
                             "missing). Seeds it was trained on (same fault profile) may not "
                             "be test seeds of this sweep")
    parser.add_argument("--traces", action="store_true",
                        help="write each episode's trace.jsonl under DIR/episodes/")
    parser.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--list-faults", action="store_true",
                        help="list the fault profiles (one line each) and exit")
    parser.add_argument("--compare", nargs=2, type=types.path, metavar=("A", "B"), default=None,
                        help="compare two results.csv (or folders); exit 0 when identical")
    parser.add_argument("--report", type=types.path, metavar="DIR", default=None,
                        help="only re-render summary.md and the plots from DIR's CSVs")
    parser.add_argument("--planner-report", type=types.path, metavar="DIR", default=None,
                        help="render `bench planner` CSVs in DIR as DIR/summary.md")


# ---- the sweep ----
@dataclass(frozen=True)
class Sweep:
    """What to run, validated."""

    tasks: tuple[str, ...]
    strategies: tuple[str, ...]
    faults: tuple[str, ...]
    seeds: tuple[int, ...]
    mode: str
    budget_s: float
    planner_config: str | None = None
    experience: tuple[tuple[str, str, str, int, int], ...] = ()

    def jobs(self, trace_root: Path | None = None) -> list[EpisodeJob]:
        """Every combination, in report order."""
        out = []
        for t, task in enumerate(self.tasks, start=1):
            for strategy in self.strategies:
                for faults in self.faults:
                    for seed in self.seeds:
                        trace = (str(trace_root / f"t{t}-{strategy}-{faults}-s{seed}")
                                 if trace_root else None)
                        out.append(EpisodeJob(t, task, strategy, faults, seed, self.mode,
                                              self.budget_s, self.planner_config, trace,
                                              self.experience))
        return out


def resolve_tasks(files: list[str] | None, specs: list[str] | None) -> list[str]:
    """Task strings from the files then the literal specs, each parsed (errors name file:line)."""
    from domains.arena import load_arena
    from domains.errors import AgentError, ConfigError
    from domains.task_files import read_task_file
    from domains.taskspec import parse_task

    arena = load_arena("2015")
    if not files and not specs:
        files = [DEFAULT_TASKS]
    tasks = []
    for name in files or []:
        lines = read_task_file(name)
        if not lines:
            raise ConfigError(f"task file {name!r} holds no task")
        for line in lines:
            try:
                parse_task(line.spec, arena)
            except AgentError as exc:
                raise ConfigError(f"{line.path}:{line.line}: {exc}") from None
            tasks.append(line.spec)
    for k, spec in enumerate(specs or [], start=1):
        try:
            parse_task(spec, arena)
        except AgentError as exc:
            raise ConfigError(f"--task #{k}: {exc}") from None
        tasks.append(spec)
    return tasks


def build_sweep(args: argparse.Namespace) -> Sweep:
    """Validate the arguments into a Sweep (ConfigError names the bad value)."""
    from agent.kb.strategies import load_strategies
    from domains.errors import ConfigError
    from sim.faults import profile_names

    known = list(load_strategies())
    strategies = args.strategies or known
    for name in strategies:
        if name not in known:
            raise ConfigError(f"--strategies: unknown strategy {name!r}; known: "
                              f"{', '.join(known)}")
    profiles = profile_names()
    for name in args.faults:
        if name not in profiles:
            raise ConfigError(f"--faults: unknown fault profile {name!r}; known: "
                              f"{', '.join(profiles)}")
    import math

    if not math.isfinite(args.budget) or args.budget <= 0:
        raise ConfigError(f"--budget must be a finite number > 0, got {args.budget}")
    if args.first_seed < 0 or args.seeds < 1:
        raise ConfigError(f"--first-seed must be >= 0 and --seeds >= 1, got "
                          f"{args.first_seed} and {args.seeds}")
    if args.planner_config:
        from agent.cli.args import check_names

        check_names(planner_config=args.planner_config)
    tasks = tuple(resolve_tasks(args.tasks, args.task))
    episodes = len(tasks) * len(set(strategies)) * len(set(args.faults)) * args.seeds
    if episodes > MAX_EPISODES:
        raise ConfigError(f"--seeds {args.seeds}: {len(tasks)} tasks x {len(set(strategies))} "
                          f"strategies x {len(set(args.faults))} fault profiles x "
                          f"{args.seeds} seeds = {episodes:,} episodes; at most "
                          f"{MAX_EPISODES:,} in one sweep")
    seeds = tuple(range(args.first_seed, args.first_seed + args.seeds))
    experience: tuple[tuple[str, str, str, int, int], ...] = ()
    if getattr(args, "experience", None) is not None:
        from domains.experience import load_experience

        exp = load_experience(args.experience)
        for profile in args.faults:
            overlap = sorted(exp.seeds(profile) & set(seeds))
            if overlap:
                raise ConfigError(
                    f"--experience {args.experience}: it was trained on seeds "
                    f"{', '.join(map(str, overlap))} of fault profile {profile!r}, which this "
                    f"sweep would test on; keep training and test seeds apart (--first-seed)")
        experience = tuple((a, p, k, n, f) for (a, p, k), (n, f) in sorted(exp.counts.items()))
    return Sweep(tasks, tuple(dict.fromkeys(strategies)),
                 tuple(dict.fromkeys(args.faults)), seeds, args.mode, args.budget,
                 args.planner_config, experience)


def run_sweep(sweep: Sweep, backend_name: str, workers: int, out: Path,
              scheduler: str | None = None, show_progress: bool = True,
              traces: bool = False) -> tuple[list[dict[str, Any]], bool]:
    """Run every job; (rows in completion order, interrupted?). Appends episodes.jsonl."""
    from tqdm import tqdm

    from agent.bench.backends import make_backend
    from agent.run_folder import check_writable

    check_writable(out)
    jobs = sweep.jobs(out / "episodes" if traces else None)
    rows: dict[int, dict[str, Any]] = {}
    interrupted = False
    bar = tqdm(total=len(jobs), unit="ep", desc="episodes", disable=not show_progress,
               file=sys.stderr, dynamic_ncols=True)
    log = (out / "episodes.jsonl").open("w", encoding="utf-8")

    def record(index: int, result: Any) -> None:
        if index in rows:
            return
        row = result if isinstance(result, dict) else error_row(jobs[index], result)
        rows[index] = row
        log.write(json.dumps(row, sort_keys=True) + "\n")
        log.flush()
        done = sum(1 for r in rows.values() if r["status"] == "COMPLETED")
        errors = sum(1 for r in rows.values() if r["status"] == "ERROR")
        bar.set_postfix_str(f"COMPLETED {done}/{len(rows)}" + (f", ERROR {errors}"
                                                               if errors else ""))
        bar.update(1)

    try:
        with make_backend(backend_name, min(workers, len(jobs)), scheduler) as backend:
            backend.submit(run_job, jobs)
            try:
                for index, result in backend.results():
                    record(index, result)
            except KeyboardInterrupt:
                from domains import interrupts

                interrupts.consume()  # handled here: the report says INCOMPLETE
                interrupted = True
                dropped = backend.cancel()
                print(f"\ninterrupted: {dropped} episodes dropped; waiting for the running "
                      f"ones (Ctrl-C again to abandon them)", file=sys.stderr)
                try:
                    for index, result in backend.results():
                        record(index, result)
                except KeyboardInterrupt:
                    backend.abort()
    finally:
        bar.close()
        log.close()
    return [rows[i] for i in sorted(rows)], interrupted


def save_sweep_experience(path: Path, sweep: Sweep, rows: list[dict[str, Any]]) -> str:
    """Add every finished episode's counts (in report order) to the experience file the
    sweep started from and save it; the header line that says which seeds were which."""
    from domains.experience import Experience, counts_from_rows, load_experience, save_experience

    before = load_experience(path)
    trained = sorted(before.seeds())
    exp = Experience(dict(before.counts), list(before.sources))
    for row in rows:
        if row.get("status") == "ERROR":
            continue
        exp.add(counts_from_rows(row.get("experience", [])),
                {"task": row["task"], "faults": row["faults"], "seed": row["seed"],
                 "strategy": row["strategy"]})
    save_experience(path, exp)
    n0 = sum(a for a, _f in before.counts.values())
    n1 = sum(a for a, _f in exp.counts.values())
    if trained:
        role = (f"loaded {n0} attempts trained on seeds {_span(trained)}; this sweep's seeds "
                f"{_span(list(sweep.seeds))} are test seeds, apart from them")
    else:
        role = (f"loaded empty; this sweep's seeds {_span(list(sweep.seeds))} are its "
                f"training seeds")
    return f"\n- experience {path}: {role}; the sweep added {n1 - n0} attempts; saved"


def _span(seeds: list[int]) -> str:
    seeds = sorted(set(seeds))
    if not seeds:
        return "none"
    if seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}..{seeds[-1]}" if len(seeds) > 1 else str(seeds[0])
    return ", ".join(map(str, seeds))


def _header(sweep: Sweep, backend: str, workers: int, elapsed: float, total: int) -> str:
    return "\n".join([
        f"- command: `youbot-agent bench strategies {' '.join(sys.argv[3:])}`"
        if sys.argv[1:3] == ["bench", "strategies"] else "- command: (library call)",
        f"- {len(sweep.tasks)} tasks x {len(sweep.strategies)} strategies x "
        f"{len(sweep.faults)} fault profiles x {len(sweep.seeds)} seeds = {total} episodes",
        f"- mode {sweep.mode}, sim budget {sweep.budget_s:g} s per episode, seeds "
        f"{sweep.seeds[0]}..{sweep.seeds[-1]}",
        f"- backend {backend}, {workers} workers, sweep wall time {elapsed:.0f} s",
    ])


def run(args: argparse.Namespace) -> int:
    """Run the sweep (or --compare / --report / --planner-report) and write the report."""
    from agent.bench import report as bench_report
    from sim.faults import profile_names

    if args.list_faults:
        from sim.faults import describe_profiles

        print(describe_profiles())
        return 0
    if args.compare:
        diffs = bench_report.compare_results(*args.compare)
        if diffs:
            print("\n".join(diffs))
            print(f"{len(diffs)} differences")
            return 3
        print("identical")
        return 0
    if args.planner_report:
        path = bench_report.write_planner_report(args.planner_report)
        print(path.read_text(encoding="utf-8"))
        return 0
    order = profile_names()
    if args.report:
        rows = bench_report.read_results(args.report)
        paths = bench_report.write_report(args.report, rows, order, plots=not args.no_plots)
        print((args.report / bench_report.SUMMARY_FILE).read_text(encoding="utf-8"))
        print("wrote " + ", ".join(str(p) for p in paths), file=sys.stderr)
        return 0

    sweep = build_sweep(args)
    total = len(sweep.jobs())
    workers = min(args.workers, total)
    start = time.perf_counter()
    rows, interrupted = run_sweep(sweep, args.backend, workers, args.out, args.scheduler,
                                  not args.quiet, args.traces)
    elapsed = time.perf_counter() - start
    experience_line = ""
    if getattr(args, "experience", None) is not None:
        experience_line = save_sweep_experience(args.experience, sweep, rows)
        print(experience_line.lstrip("- "), file=sys.stderr)
    note = (f"INCOMPLETE: interrupted after {len(rows)} of {total} episodes"
            if interrupted else "")
    paths = bench_report.write_report(args.out, rows, order,
                                      _header(sweep, args.backend, workers, elapsed, total)
                                      + experience_line,
                                      note, plots=not args.no_plots, workers=workers)
    (args.out / "sweep.json").write_text(json.dumps(
        {**asdict(sweep), "backend": args.backend, "workers": workers,
         "wall_time_s": round(elapsed, 1), "episodes": len(rows), "total": total,
         "interrupted": interrupted}, indent=2) + "\n", encoding="utf-8")
    table = bench_report.summary_table(bench_report.summarize(rows, order))
    print(table)
    print(f"{len(rows)}/{total} episodes in {elapsed:.1f} s; wrote "
          + ", ".join(str(p) for p in paths), file=sys.stderr)
    return 130 if interrupted else 0
