"""Named planner configurations: a registry name -> `PlannerConfig` (Fast Downward 26.6 syntax).

- The driver's aliases that are one search (lama, lama-first, seq-sat-lama-2011,
  seq-opt-lmcut, seq-opt-bjolp): their search strings, copied verbatim from the
  driver's `aliases.py` (a test checks they still match), so they also run on the
  fast path (in-process translation + the `downward` binary).
- The driver's portfolios (seq-sat-fdss-*, seq-opt-fdss-*, ...): `alias=` only,
  they run through the driver.
- The ten 2016 parameter sets `2016-c{1,2}-w{1..5}`: lazy weighted A* over ff and
  the landmark-sum heuristic (RHW landmarks with reasonable orders), preferred
  operators from both, the heuristics' cost type normal (c1) or plus-one (c2),
  weight w. Mercury's red-black heuristic does not exist in this Fast Downward;
  ff is the closest stand-in.
- `anytime`: lama-first's greedy phase, then lazy w-A* with w = 5, 4, 3, 2, 1
  (plus-one costs), each phase bounded by the best cost so far, until the time
  limit; every plan found is kept with the time it was found.
- `default`: `anytime` on the compact domain, `fast`: lama-first on the compact
  domain (one plan, lowest latency, for replanning inside the knowledge base).
- `portfolio` (what `default` means for a user's own PDDL files, `plan --domain
  --problem`): `chain-compact`, `wastar3-compact` and `routing-compact` at once,
  the Fast Downward searches one process per core, on one shared translation; on
  the compact reformulation when the domain is the 2016 atwork model
  (planning.reformulate), else on the files. `routing-compact` (planning.routing,
  in this process) is a pickup-and-delivery local search that applies to compact
  transport tasks with `on` goals only; elsewhere it is left out. On other domains
  `chain-compact` runs as its `generic` stand-in `chain-explore` (fdss-2018-01's
  type-based exploration first, then LAMA's bounded w-A* phases): at 6 s of CPU
  it solved 4 first IPC problems lama-first did not (maintenance-sat14,
  parking-sat14, recharging-robots-sat23, floortile-sat11) and lost none of the
  ones lama-first solved (docs/measurements.md, session 4); `wastar3-compact`
  solves the floortile ones that both greedy searches miss. The former pair
  (without routing) stays as `portfolio-v2`. `chain-compact`: lama-first's greedy
  phase, a plus-one greedy phase, then lazy w-A* w = 5, 3, 2 over the plus-one
  heuristics, w = 3, 2 over the heuristics with the real costs (other plateaus:
  on problems where every plus-one search sat on one plan, these found a cheaper
  one within a second), and w = 1 plus-one, each phase unbounded (it finds its own
  plan; Fast Downward reports only cheaper ones), so the chain ends by itself
  (usually 1-3 s at 25 objects; on some problems its w = 1 phase takes the whole
  limit, e.g. seed 11025 of the user-PDDL bench); then, on the same core,
  `tail-compact` (lazy w-A* w = 1 repeated) bounded by the chain's best cost, for
  the time left (planning.portfolio). `wastar3-compact`: lazy w-A* w = 3
  unbounded, then w = 2, 1 bounded by the best cost so far, until the limit.
  Why unbounded phases: a phase bounded by the best cost is all or nothing: when
  its own weight would find only dearer plans, it searches the whole space below
  the bound. The former member `default` (greedy, then bounded w = 5..1) found
  its greedy plan in 0.03 s and then spent the whole rest in the bounded w = 5
  phase on 4 of 10 random 25-object problems (e.g. 172 for 10 s on seed 5025,
  where the unbounded chain reaches 134 in 2.4 s; 193 for 60 s on seed 13025).
  Measured in docs/measurements.md ("Plan quality on user PDDL"); the former
  pair stays as `portfolio-v1` for comparisons.
- A configuration may also be an external planner (`command`, from
  `plan --planner-cmd` or a YAML file named as `FILE.yaml:NAME`).
- `bounded`: lama-first's greedy phase, a plus-one greedy phase, then lazy w-A* with
  w = 5, 3, 2, each run once and NOT bounded by the best cost so far: every phase
  finds a plan of its own and stops, so the search ends by itself and the plan does
  not depend on how fast the machine is. Episodes use it for first plans, because a
  time-bounded anytime search would make traces differ between identical runs.
  Why unbounded: a phase bounded by the best cost must exhaust the space below it
  when there is no cheaper plan, and that blew up (the former w = 5, 3, 2, 1 chain
  took 5-22 s on bench-5 task 1 and 4, and a bounded w = 5 phase hit a 60 s limit at
  15 objects). Measured on the loaded machine (14 Dec 2026, `bounded` now against
  before): bench-5 costs 46 / 54 / 48 / 46 / 58 against 44 / 49 / 42 / 46 / 51, in
  0.3-0.6 s each; random 15 / 25 objects in 0.8-1.6 s (seeds 0-2).

Why (measured on this machine, random BTT tasks on the 2015 arena, median of 3
seeds, 10 s limit, `youbot-agent bench planner --configs ... --runs 3`): the first
plan of `default` comes at 0.07 / 0.08 / 0.12 / 0.20 s for 5 / 10 / 15 / 25
objects, its best cost within 10 s is 42 / 69 / 89 / 141, against 42 / 69 / 120 /
158 for `anytime` on the main domain; one lama-first plan costs 118 / 178 / 203
(main) and 109 / 134 / 213 (compact) for 10 / 15 / 25 objects. The 2016 reference
problem: cost 31 (optimal) in 0.13 s.
`fast` answers a 5-object task in about 60 ms (the knowledge base's replan target
is < 150 ms); `default` uses its whole time limit on tasks of 5+ objects.
"""

from __future__ import annotations

import shlex
from dataclasses import dataclass, replace
from pathlib import Path

from domains.errors import PlanningError

_LM = "landmark_sum(lm_factory=lm_reasonable_orders_hps(lm_rhw()),pref=false)"
_LM_POS = "landmark_sum(lm_reasonable_orders_hps(lm_rhw()),pref={pref})"


@dataclass(frozen=True)
class PlannerConfig:
    """How to call Fast Downward: search arguments for `downward`, or a driver alias."""

    name: str
    description: str
    search: tuple[str, ...] = ()  # arguments for the downward binary, e.g. ("--search", "...")
    alias: str | None = None  # driver-only alias (portfolios)
    anytime: bool = False  # keeps improving until the time limit
    variant: str = "main"  # domain variant the problem is written for: main | compact
    command: tuple[str, ...] = ()  # an external planner: argv with {domain} {problem} {plan}
    members: tuple[str, ...] = ()  # a portfolio: configurations run at once, best plan wins
    then: str | None = None  # portfolio members: config run next on the same core (bounded)
    native: str = ""  # an in-process search of this project instead of Fast Downward: "routing"
    generic: str | None = None  # portfolio members: what runs instead on files not reformulated

    def search_string(self) -> str:
        """The search arguments as one line (for reports)."""
        if self.command:
            return "command: " + shlex.join(self.command)
        if self.members:
            return "portfolio: " + " + ".join(self.members)
        if self.native:
            return f"in-process search: {self.native} (planning.{self.native})"
        line = f"--alias {self.alias}" if self.alias else " ".join(self.search)
        return f"{line}; then {self.then} (bound: best cost)" if self.then else line


def _lama(pref: str) -> tuple[str, ...]:
    lm = _LM_POS.format(pref=pref)
    return (
        "--search", "--if-unit-cost",
        f"let(hlm,{lm},let(hff,ff(),iterated([lazy_greedy([hff,hlm],preferred=[hff,hlm]),"
        "lazy_wastar([hff,hlm],preferred=[hff,hlm],w=5),"
        "lazy_wastar([hff,hlm],preferred=[hff,hlm],w=3),"
        "lazy_wastar([hff,hlm],preferred=[hff,hlm],w=2),"
        "lazy_wastar([hff,hlm],preferred=[hff,hlm],w=1)],repeat_last=true)))",
        "--if-non-unit-cost",
        f"let(hlm1,eval_modify_costs({lm},cost_type=one),"
        "let(hff1,eval_modify_costs(ff(),cost_type=one),"
        f"let(hlm2,eval_modify_costs({lm},cost_type=plusone),"
        "let(hff2,eval_modify_costs(ff(),cost_type=plusone),"
        "iterated([lazy_greedy([hff1,hlm1],preferred=[hff1,hlm1],cost_type=one,"
        "reopen_closed=false),"
        "lazy_greedy([hff2,hlm2],preferred=[hff2,hlm2],reopen_closed=false),"
        "lazy_wastar([hff2,hlm2],preferred=[hff2,hlm2],w=5),"
        "lazy_wastar([hff2,hlm2],preferred=[hff2,hlm2],w=3),"
        "lazy_wastar([hff2,hlm2],preferred=[hff2,hlm2],w=2),"
        "lazy_wastar([hff2,hlm2],preferred=[hff2,hlm2],w=1)],repeat_last=true)))))",
        "--always",
    )


LAMA_FIRST = (
    "--search",
    f"let(hlm,eval_modify_costs({_LM},cost_type=one),"
    "let(hff,eval_modify_costs(ff(),cost_type=one),"
    "lazy_greedy([hff,hlm],preferred=[hff,hlm],cost_type=one,reopen_closed=false)))",
)


def wastar_2016(cost_type: str, w: int) -> tuple[str, ...]:
    """One 2016 parameter set: lazy w-A*, ff + landmarks with `cost_type`, preferred ops."""
    return (
        "--search",
        f"let(hff,eval_modify_costs(ff(),cost_type={cost_type}),"
        f"let(hlm,eval_modify_costs({_LM},cost_type={cost_type}),"
        f"lazy_wastar([hff,hlm],preferred=[hff,hlm],w={w})))",
    )


BOUND_SLOT = "bound=infinity"  # in a `then` config's search: replaced by bound=COST

# The first component of seq-sat-fdss-2018/2023 (fdss-2018-01): lama-first's heuristics in a
# lazy search that alternates them with type-based exploration (a plateau escape).
EXPLORE = ("lazy(alt([single(hff1),single(hff1,pref_only=true),single(hlm1),"
           "single(hlm1,pref_only=true),type_based([hff1,g()])],boost=1000),"
           "preferred=[hff1,hlm1],cost_type=one,reopen_closed=false,randomize_successors=true,"
           "preferred_successors_first=false),")


def anytime_search(weights: tuple[int, ...] = (5, 4, 3, 2, 1),
                   repeat_last: bool = True, greedy: bool = True,
                   pass_bound: bool = True, bound_slot: bool = False,
                   normal: tuple[int, ...] = (), explore: bool = False) -> tuple[str, ...]:
    """lama-first's greedy phase (unless not `greedy`), then lazy w-A* (plus-one heuristics)
    for each weight; `repeat_last` keeps searching with the last weight until the time
    limit. `pass_bound=False`: a plus-one greedy phase after the first, and no phase is
    bounded by the best cost so far (each finds a plan of its own and stops; Fast
    Downward still reports only plans cheaper than the best). `bound_slot`: the search
    takes an initial bound (`with_bound`), for a `then` config. `normal`: lazy w-A*
    phases with these weights over the heuristics with their real (normal) costs,
    before the last weight's phase. `explore`: the first phase is `EXPLORE` (fdss-2018-01)
    instead of lama-first's greedy search."""
    plus = [f"lazy_wastar([hff2,hlm2],preferred=[hff2,hlm2],w={w})" for w in weights]
    real = [f"lazy_wastar([hff,hlm],preferred=[hff,hlm],w={w})" for w in normal]
    phases = ",".join(plus[:-1] + real + plus[-1:])
    if not pass_bound:
        phases = "lazy_greedy([hff2,hlm2],preferred=[hff2,hlm2],reopen_closed=false)," + phases
    bound = ("" if pass_bound else ",pass_bound=false") + ("," + BOUND_SLOT if bound_slot else "")
    first = ("lazy_greedy([hff1,hlm1],preferred=[hff1,hlm1],cost_type=one,"
             "reopen_closed=false)," if greedy else "")
    first = EXPLORE if explore else first
    return (
        "--search",
        f"let(hlm1,eval_modify_costs({_LM},cost_type=one),"
        "let(hff1,eval_modify_costs(ff(),cost_type=one),"
        f"let(hlm2,eval_modify_costs({_LM},cost_type=plusone),"
        "let(hff2,eval_modify_costs(ff(),cost_type=plusone),"
        + (f"let(hlm,{_LM},let(hff,ff()," if normal else "")
        + f"iterated([{first}{phases}],repeat_last={str(repeat_last).lower()}{bound})))))"
        + ("))" if normal else ""),
    )


def cost_aware_search(weights: tuple[int, ...] = (2, 1)) -> tuple[str, ...]:
    """lama-first's greedy phase (unit costs: a plan fast), then eager w-A* over ff with
    plus-one costs for each weight, every phase once and unbounded, so the search stops by
    itself; Fast Downward keeps the cheapest plan. The eager phases are what make costs
    count: on bench-5 with learned move costs (S2 failing) `bounded` (lazy phases) kept two
    visits to S2 in task 2 and added one in task 4, these phases visit it once."""
    phases = ",".join(f"eager_wastar([hff2],preferred=[hff2],w={w})" for w in weights)
    return (
        "--search",
        f"let(hlm1,eval_modify_costs({_LM},cost_type=one),"
        "let(hff1,eval_modify_costs(ff(),cost_type=one),"
        "let(hff2,eval_modify_costs(ff(),cost_type=plusone),"
        "iterated([lazy_greedy([hff1,hlm1],preferred=[hff1,hlm1],cost_type=one,"
        f"reopen_closed=false),{phases}],repeat_last=false,pass_bound=false))))",
    )


def _registry() -> dict[str, PlannerConfig]:
    configs = [
        PlannerConfig("lama-first", "driver alias: greedy search, ff + landmarks, unit costs",
                      LAMA_FIRST),
        PlannerConfig("lama", "driver alias: LAMA 2011 anytime (pref=false)", _lama("false"),
                      anytime=True),
        PlannerConfig("seq-sat-lama-2011", "driver alias: LAMA 2011 anytime (pref=true)",
                      _lama("true"), anytime=True),
        PlannerConfig("seq-opt-lmcut", "driver alias: optimal A* with LM-cut",
                      ("--search", "astar(lmcut())")),
        PlannerConfig("seq-opt-bjolp", "driver alias: optimal A* with landmark cost partitioning",
                      ("--search", "let(lmc,landmark_cost_partitioning(lm_reasonable_orders_hps("
                       "lm_merged([lm_rhw(),lm_hm(m=1)]))),astar(lmc,lazy_evaluator=lmc))")),
    ]
    for portfolio in ("seq-sat-fdss-1", "seq-sat-fdss-2", "seq-sat-fdss-2014",
                      "seq-sat-fdss-2018", "seq-sat-fdss-2023", "seq-opt-fdss-1",
                      "seq-opt-fdss-2", "seq-opt-merge-and-shrink", "seq-sat-fd-autotune-1",
                      "seq-sat-fd-autotune-2"):
        configs.append(PlannerConfig(portfolio, "driver alias/portfolio (runs via the driver)",
                                     alias=portfolio,
                                     anytime=portfolio.startswith("seq-sat")))
    for c, cost_type in ((1, "normal"), (2, "plusone")):
        for w in range(1, 6):
            configs.append(PlannerConfig(
                f"2016-c{c}-w{w}",
                f"2016 parameter set: lazy w-A* w={w}, ff + landmarks, cost type {cost_type}",
                wastar_2016(cost_type, w)))
    configs += [
        PlannerConfig("anytime", "lama-first, then lazy w-A* w=5,4,3,2,1 until the time limit",
                      anytime_search(), anytime=True),
        PlannerConfig("anytime-compact", "anytime on the compact domain", anytime_search(),
                      anytime=True, variant="compact"),
        PlannerConfig("lama-first-compact", "lama-first on the compact domain", LAMA_FIRST,
                      variant="compact"),
        PlannerConfig("wastar3-compact", "lazy w-A* w=3,2,1 (no greedy phase), compact",
                      anytime_search((3, 2, 1), greedy=False), anytime=True, variant="compact"),
        PlannerConfig("lama-2011-compact", "seq-sat-lama-2011 on the compact domain",
                      _lama("true"), anytime=True, variant="compact"),
        PlannerConfig("chain-compact", "lama-first, plus-one greedy, lazy w-A* w=5,3,2 (plus-one "
                      "heuristics), w=3,2 (real-cost heuristics), w=1 (plus-one), each "
                      "unbounded and once, on the compact domain; in a portfolio then "
                      "tail-compact bounded by its best cost",
                      anytime_search((5, 3, 2, 1), repeat_last=False, pass_bound=False,
                                     normal=(3, 2)),
                      anytime=True, variant="compact", then="tail-compact",
                      generic="chain-explore"),
        PlannerConfig("chain-explore", "fdss-2018-01 (lama-first's heuristics alternating with "
                      "type-based exploration), then lazy w-A* w=5,3,2,1 (plus-one heuristics) "
                      "bounded by the best cost, the last repeated: chain-compact's stand-in "
                      "on files that are not the atwork domain",
                      anytime_search((5, 3, 2, 1), explore=True), anytime=True),
        PlannerConfig("routing-compact", "pickup-and-delivery routing search (cheapest "
                      "insertion, then large-neighbourhood search) on the compact reformulation "
                      "of a 2016 atwork transport problem; in-process, user PDDL only",
                      anytime=True, variant="compact", native="routing"),
        PlannerConfig("tail-compact", "lazy w-A* w=1 (plus-one heuristics) repeated, from an "
                      "initial bound (the best cost so far), on the compact domain",
                      anytime_search((1,), greedy=False, bound_slot=True), anytime=True,
                      variant="compact"),
    ]
    return {c.name: c for c in configs}


CONFIGS: dict[str, PlannerConfig] = _registry()
CONFIGS["default"] = PlannerConfig("default", "anytime-compact: " + CONFIGS["anytime"].description,
                                   anytime_search(), anytime=True, variant="compact")
CONFIGS["bounded"] = PlannerConfig(
    "bounded", "lama-first, plus-one greedy, then lazy w-A* w=5,3,2, each unbounded and once, "
    "on the compact domain: stops by itself, so its plans do not depend on machine speed "
    "(episodes use it)",
    anytime_search((5, 3, 2), repeat_last=False, pass_bound=False), variant="compact")
CONFIGS["cost-aware"] = PlannerConfig(
    "cost-aware", "lama-first, then eager w-A* w=2 and w=1 over ff with plus-one costs, each "
    "unbounded and once, on the compact domain: stops by itself and weighs action costs "
    "(learned-costs plans with it)",
    cost_aware_search(), variant="compact")
CONFIGS["portfolio"] = PlannerConfig(
    "portfolio", "user PDDL default: chain-compact (then tail-compact) and wastar3-compact at "
    "once, one process per core, on the compact reformulation when the domain is the 2016 "
    "atwork model, there also routing-compact (in this process); best plan", anytime=True,
    members=("chain-compact", "wastar3-compact", "routing-compact"))
CONFIGS["portfolio-v2"] = PlannerConfig(
    "portfolio-v2", "the user PDDL default of 15 Dec 2026 before routing-compact (for "
    "comparisons): chain-compact (then tail-compact) and wastar3-compact", anytime=True,
    members=("chain-compact", "wastar3-compact"))
CONFIGS["portfolio-v1"] = PlannerConfig(
    "portfolio-v1", "the user PDDL default until 15 Dec 2026 (for comparisons): "
    "wastar3-compact and anytime-compact at once", anytime=True,
    members=("wastar3-compact", "anytime-compact"))
CONFIGS["fast"] = PlannerConfig("fast", "lama-first on the compact domain: one plan, low latency",
                                LAMA_FIRST, variant="compact")


def with_bound(config: PlannerConfig, cost: int) -> PlannerConfig:
    """`config` (built with a bound slot) searching only for plans cheaper than `cost`."""
    if not any(BOUND_SLOT in arg for arg in config.search):
        raise PlanningError(f"planner config {config.name} takes no bound")
    return replace(config, search=tuple(a.replace(BOUND_SLOT, f"bound={cost}")
                                        for a in config.search))


PLACEHOLDERS = ("{domain}", "{problem}", "{plan}")


def command_config(template: str, name: str = "command", description: str = "",
                   variant: str = "main", anytime: bool = True) -> PlannerConfig:
    """A configuration that runs an external planner: `template` is split like a shell
    line (no shell runs it) and must name `{domain}`, `{problem}` and `{plan}`."""
    try:
        argv = tuple(shlex.split(template))
    except ValueError as exc:
        raise PlanningError(f"planner command {template!r}: {exc}") from None
    if not argv:
        raise PlanningError("planner command is empty")
    missing = [p for p in PLACEHOLDERS if not any(p in a for a in argv)]
    if missing:
        raise PlanningError(f"planner command {template!r} lacks {', '.join(missing)}")
    if variant not in ("main", "compact"):
        raise PlanningError(f"planner {name}: unknown domain variant {variant!r} (main, compact)")
    return PlannerConfig(name, description or f"external planner: {template}",
                         command=argv, anytime=anytime, variant=variant)


def load_config_file(path: str | Path) -> dict[str, PlannerConfig]:
    """Planner configurations from YAML: `planners: {NAME: {command: TEMPLATE,
    description: ..., variant: main|compact, anytime: true}}`; errors name the file."""
    from domains.yaml_files import load_yaml

    data = load_yaml(path, "planner configuration")
    planners = data.get("planners") if isinstance(data, dict) else None
    if not isinstance(planners, dict) or not planners:
        raise PlanningError(f"{path}: expected a mapping 'planners: {{NAME: {{command: ...}}}}'")
    out: dict[str, PlannerConfig] = {}
    for name, spec in planners.items():
        if not isinstance(spec, dict) or not isinstance(spec.get("command"), str):
            raise PlanningError(f"{path}: planner {name!r} needs 'command: TEMPLATE'")
        unknown = set(spec) - {"command", "description", "variant", "anytime"}
        if unknown:
            raise PlanningError(f"{path}: planner {name!r}: unknown keys {sorted(unknown)}")
        out[str(name)] = command_config(spec["command"], str(name),
                                        str(spec.get("description", "")),
                                        str(spec.get("variant", "main")),
                                        bool(spec.get("anytime", True)))
    return out


def get_config(name: str | PlannerConfig) -> PlannerConfig:
    """The configuration called `name` (a registered name, or `FILE.yaml:NAME` for one
    defined in a YAML file); an unknown name raises PlanningError listing the known."""
    if isinstance(name, PlannerConfig):
        return name
    if name not in CONFIGS and (".yaml:" in name or ".yml:" in name):
        path, _, key = name.rpartition(":")
        configs = load_config_file(path)
        if key not in configs:
            raise PlanningError(f"{path}: no planner {key!r}; defined: {', '.join(configs)}")
        return configs[key]
    try:
        return CONFIGS[name]
    except KeyError:
        raise PlanningError(f"unknown planner config {name!r}; known: "
                            + ", ".join(sorted(CONFIGS)) + " (or FILE.yaml:NAME)") from None
