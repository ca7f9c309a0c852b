"""Run one episode: the CLIPS executive drives the simulated youBot through a task.

The default is a 3-object BTT on the 2015 arena (`domains/atwork/tasks/default.txt`),
the planner with replan-on-failure, no faults, dynamic physics, headless. Progress
(each dispatched action with its goal) goes to stderr, the summary to stdout.
With --out, writes trace.jsonl (every fact change, rule firing, skill request and
result, plan, observation; flushed per event), summary.json, map.png (a labelled
top-down map: stations, path, objects' start and end, failures), timeline.png (skills,
faults, plans and replans) and frames/ (arm-camera images after each perception).

examples:
  youbot-agent run --out out/default
  youbot-agent run --task 'BTT<initialsituation(<S1,(R20,M20)>);goalsituation(<S5,line(R20,M20)>)>'
  youbot-agent run --task @reference --strategy retry-then-replan --faults moderate --seed 3
  youbot-agent run --mode kinematic --strategy rules-only --json
  youbot-agent run --out out/live --serve --port 8765   # watch it at http://127.0.0.1:8765/
  youbot-agent run --mode kinematic --video out/episode.gif    # or .mp4 (imageio-ffmpeg)
With --serve the page of `youbot-agent view` follows the episode live (in a process of its
own) and stays up after the episode until Ctrl-C; --serve-wait S holds the episode up to S
seconds until a page is watching. Without --out, --serve writes the run to the cache
folder's `serve/` (`$YOUBOT_AGENT_CACHE_DIR`, else ~/.cache/youbot-agent; emptied by the
next such run): nothing is written anywhere else.
Strategies: see rules/strategies.yaml (`youbot-agent run --list-strategies`).
Own copies of the data files: set YOUBOT_AGENT_DATA to a folder holding any of
objects.yaml, strategies.yaml, faults.yaml; those are read instead of the shipped ones.
Limits: --budget sim seconds (default 900), --wall-limit wall-clock seconds (default
1800, world building included): either ends the episode with status TIMEOUT.
--out is checked and locked before any work (a second run on a busy folder refuses);
summary.json is written at the start (status RUNNING) and replaced at the end.
Exit code: 0 when the episode COMPLETED, 3 otherwise (PARTIAL, FAILED, ERROR, ...),
1 on bad input, 2 on a usage error, 130 / 143 on SIGINT / SIGTERM (summary.json then
says INTERRUPTED, with what was achieved so far).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from agent.cli import args as types


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `youbot-agent run`."""
    parser.add_argument("--task", default="default",
                        help="task string, 'default', or @FILE / a tasks file (its first task)")
    parser.add_argument("--arena", default="2015", help="arena name or YAML path (default 2015)")
    parser.add_argument("--strategy", default="replan-on-failure",
                        help="strategy name from rules/strategies.yaml")
    parser.add_argument("--faults", default="none",
                        help="fault profile of sim/faults.yaml: mixed none, light, moderate, "
                             "harsh, or one family alone, e.g. grasp-moderate (list: "
                             "`youbot-agent bench strategies --list-faults`)")
    parser.add_argument("--seed", type=types.seed, default=0,
                        help="seed for poses and faults (an integer >= 0)")
    parser.add_argument("--mode", choices=("dynamic", "kinematic"), default="dynamic",
                        help="physics fidelity (default dynamic)")
    parser.add_argument("--gui", action="store_true", help="open the PyBullet window")
    parser.add_argument("--out", type=types.path, default=None,
                        help="folder for trace.jsonl, summary.json and the pictures")
    parser.add_argument("--budget", type=types.seconds, default=900.0,
                        help="sim-time budget in seconds (default 900)")
    parser.add_argument("--wall-limit", type=types.seconds, default=None, metavar="SECONDS",
                        help="wall-clock limit in seconds (default 1800)")
    parser.add_argument("--planner-config", default=None,
                        help="planner configuration (see `youbot-agent plan --list-configs`)")
    parser.add_argument("--experience", type=types.path, default=None, metavar="FILE",
                        help="experience file (JSON): attempt / failure counts loaded at the "
                             "start and saved with this episode's counts at the end "
                             "(created if missing)")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.add_argument("--quiet", action="store_true", help="no progress lines")
    parser.add_argument("--list-strategies", action="store_true",
                        help="list the strategies and exit")
    parser.add_argument("--video", type=types.path, default=None, metavar="FILE",
                        help="record the episode from a fixed overhead camera (.gif or .mp4; "
                             "one frame per sim second, slow)")
    parser.add_argument("--serve", action="store_true",
                        help="serve the live viewer page while the episode runs")
    parser.add_argument("--port", type=types.port, default=8765,
                        help="viewer port (default 8765)")
    parser.add_argument("--host", default="127.0.0.1",
                        help="viewer address (default 127.0.0.1: this machine only)")
    parser.add_argument("--serve-wait", type=types.seconds, default=None, metavar="S",
                        help="with --serve: wait up to S seconds for a page before starting")
    parser.add_argument("--pace", type=types.ratio, default=None, metavar="X",
                        help="at most X sim seconds per wall second, e.g. 20 to watch a "
                             "kinematic episode live (default: as fast as it runs); changes "
                             "nothing in the trace but the wall-clock fields")


def run(args: argparse.Namespace) -> int:
    """Play the episode and print its summary."""
    from domains import interrupts

    # A signal inside an import would leave a half-imported module behind, and the
    # summary of the interrupted run needs those modules: held until here.
    with interrupts.deferred():
        if args.list_strategies:
            from agent.kb.strategies import load_strategies

            for name, strategy in load_strategies().items():
                print(f"{name:20} {strategy.expansion:8} {strategy.description}")
            return 0
        types.check_names(args.strategy, args.faults, args.planner_config)
        if args.gui:
            types.check_display()
        if args.serve:
            from agent.view.live import LiveViewer

            if args.out is None:
                args.out = serve_folder()
    viewer = None
    if args.serve:
        viewer = LiveViewer(args.out, args.port, args.host)
        print(f"live view of {args.out} at {viewer.url}", file=sys.stderr, flush=True)
        if args.serve_wait and not viewer.wait_for_page(args.serve_wait):
            print(f"no page connected within {args.serve_wait:g} s; starting anyway",
                  file=sys.stderr, flush=True)
    try:
        code = _play(args)
    except BaseException:
        if viewer is not None:
            viewer.close()
        raise
    if viewer is not None:
        _linger(viewer)
    return code


def serve_folder() -> Path:
    """Where `run --serve` without --out writes its run: `<cache folder>/serve`, emptied
    first (one such run at a time: its lock refuses a second)."""
    import shutil

    from agent.run_folder import LOCK, RunFolder
    from domains.errors import ConfigError
    from domains.paths import cache_dir

    cache = cache_dir()
    if cache is None:
        raise ConfigError("run --serve without --out writes to the cache folder, which "
                          "YOUBOT_AGENT_NO_CACHE turns off: give --out FOLDER")
    folder = cache / "serve"
    with RunFolder(folder, "run --serve (no --out):"):
        for entry in folder.iterdir():
            if entry.name == LOCK:
                continue
            if entry.is_dir() and not entry.is_symlink():
                shutil.rmtree(entry)
            else:
                entry.unlink()
    return folder


def _linger(viewer: Any) -> None:
    """Keep the page up after the episode until Ctrl-C, then stop the viewer."""
    from domains import interrupts

    try:
        print(f"episode over; the page stays at {viewer.url} until Ctrl-C", file=sys.stderr,
              flush=True)
        interrupts.raise_pending()  # Ctrl-C came while the summary was printed
        viewer.wait()
    except KeyboardInterrupt:
        interrupts.consume()  # the expected way to end the lingering page, not an abort
    finally:
        viewer.close()


def on_interrupt(args: argparse.Namespace, exc: KeyboardInterrupt) -> int | None:
    """Called by the CLI on SIGINT/SIGTERM: if the episode did not write its summary yet
    (a signal while importing or checking), leave summary.json INTERRUPTED anyway, unless
    another run holds the folder. A signal after the episode ended changes nothing: the
    episode's own exit code (returned) stands."""
    import signal

    from domains.errors import AgentError

    if getattr(args, "exit_code", None) is not None:
        return int(args.exit_code)
    if args.out is None or getattr(exc, "summary", None) is not None:
        return None
    try:
        from agent.episode import EpisodeConfig, starting_summary
        from agent.run_folder import RunFolder

        name = signal.Signals(getattr(exc, "signum", signal.SIGINT)).name
        config = EpisodeConfig(task=args.task, arena=args.arena, strategy=args.strategy,
                               faults=args.faults, seed=args.seed, mode=args.mode)
        with RunFolder(args.out) as folder:
            folder.write_summary(starting_summary(
                config, "INTERRUPTED", f"interrupted by {name} before the episode "
                f"started").to_json())
    except (AgentError, OSError):
        pass  # the folder is busy or unusable: nothing to record
    except Exception as failure:  # e.g. a module left half-imported by the signal
        print(f"youbot-agent run: could not record the interrupt in {args.out}: "
              f"{type(failure).__name__}: {failure}", file=sys.stderr)


def _play(args: argparse.Namespace) -> int:
    """Build and play the episode, print the summary; the exit code."""
    from domains import interrupts
    from domains.experience import counts_from_rows, load_experience, save_experience

    with interrupts.deferred():  # a signal mid-import would leave half-imported modules
        from agent.episode import EpisodeConfig, EpisodeInterrupted, run_episode

    experience = load_experience(args.experience) if args.experience else None
    extra: dict[str, Any] = {"planner_config": args.planner_config} \
        if args.planner_config else {}
    if args.wall_limit is not None:
        extra["wall_limit_s"] = args.wall_limit
    if args.pace is not None:
        extra["pace"] = args.pace
    config = EpisodeConfig(task=args.task, arena=args.arena, strategy=args.strategy,
                           faults=args.faults, seed=args.seed, mode=args.mode, gui=args.gui,
                           out=args.out, budget_s=args.budget, video=args.video,
                           experience=experience, **extra)

    def progress(line: str) -> None:
        print(line, file=sys.stderr, flush=True)

    summary = None
    try:
        with interrupts.deferred():  # signals raise at the episode's safe points only
            summary = run_episode(config, None if args.quiet else progress)
            args.exit_code = 0 if summary.status == "COMPLETED" else 3
    except EpisodeInterrupted as exc:
        print(json.dumps(exc.summary.to_json()) if args.json else exc.summary.format())
        raise
    except KeyboardInterrupt:
        if summary is None:
            raise
        # else the episode had ended, its summary written, before the signal: it stands
    with interrupts.shielded():  # the outcome is decided: a signal now changes nothing
        if experience is not None:
            experience.add(counts_from_rows(summary.experience),
                           {"task": summary.task, "faults": summary.faults,
                            "seed": summary.seed, "strategy": summary.strategy})
            print(f"experience: {save_experience(args.experience, experience)}",
                  file=sys.stderr)
        print(json.dumps(summary.to_json()) if args.json else summary.format())
    return int(args.exit_code)  # a signal held since is raised by the CLI: on_interrupt
