"""The own validator on ADL, derived predicates and action costs, cross-checked with
unified-planning: same verdict on every plan Fast Downward finds and on broken variants,
cost = the sum Fast Downward reports, metric = initial total-cost + cost."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import pytest
from upcheck import validate_with_up

from domains.errors import PlanningError
from planning.fd import PlanStatus
from planning.pddl_model import load_domain, load_problem, parse_domain, parse_problem
from planning.pipeline import plan_files
from planning.plan import GroundAction
from planning.validate import replay

DATA = Path(__file__).parent / "data" / "ipc"
PAIRS = {"power": (5, None), "briefcase": (7, None), "ferry": (20, 27)}


def _files(name: str) -> tuple[Path, Path]:
    return DATA / f"{name}-domain.pddl", DATA / f"{name}-problem.pddl"


def _fed(term: str, depth: int) -> str:
    """`(fed term)` unrolled to paths of at most `depth` links (no derived predicates)."""
    if depth == 0:
        return f"(= {term} source)"
    var = f"?m{depth}"
    return (f"(or (= {term} source) (exists ({var} - node) (and {_fed(var, depth - 1)} "
            f"(closed {var} {term}))))")


def _power_without_axioms(tmp_path: Path) -> Path:
    """The power domain with its derived predicates expanded by hand (unified-planning
    reads no :derived). The longest link path in power-problem has 3 links; depth 4."""
    fed = _fed("?n", 4)
    unsafe = "(exists (?u - node) (and " + _fed("?u", 4) + " (faulty ?u)))"
    text = f"""(define (domain power)
  (:requirements :adl)
  (:types node)
  (:constants source - node)
  (:predicates (link ?a ?b - node) (closed ?a ?b - node) (faulty ?n - node))
  (:action close :parameters (?a ?b - node)
    :precondition (and (link ?a ?b) (not (closed ?a ?b)) (not {unsafe}))
    :effect (closed ?a ?b))
  (:action open :parameters (?a ?b - node) :precondition (closed ?a ?b)
    :effect (not (closed ?a ?b)))
  (:action repair :parameters (?n - node) :precondition (and (faulty ?n) (not {fed}))
    :effect (not (faulty ?n))))"""
    problem = (DATA / "power-problem.pddl").read_text()
    goal = f"(:goal (and {_fed('n3', 4)} {_fed('n4', 4)} (not {unsafe}))))"
    (tmp_path / "power-up-domain.pddl").write_text(text)
    (tmp_path / "power-up-problem.pddl").write_text(problem[:problem.index("(:goal")] + goal)
    return tmp_path


def _variants(plan: tuple[GroundAction, ...]) -> list[tuple[GroundAction, ...]]:
    """Broken or reordered variants: each step dropped, each adjacent pair swapped,
    each step doubled."""
    out = []
    for i in range(len(plan)):
        out.append(plan[:i] + plan[i + 1:])
        out.append((*plan[:i], plan[i], *plan[i:]))
        if i + 1 < len(plan):
            out.append((*plan[:i], plan[i + 1], plan[i], *plan[i + 2:]))
    return out


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(PAIRS))
def test_planned_and_broken_plans_agree_with_unified_planning(name, tmp_path):
    domain_path, problem_path = _files(name)
    up_files = _files(name)
    if name == "power":
        up = _power_without_axioms(tmp_path)
        up_files = (up / "power-up-domain.pddl", up / "power-up-problem.pddl")
    result = plan_files(domain_path, problem_path, time_limit_s=8)
    assert result.status is PlanStatus.SOLVED and result.valid, result.reason
    cost, metric = PAIRS[name]
    assert (result.cost, result.metric) == (cost, metric)  # optimal for these small tasks
    domain = load_domain(domain_path)
    problem = load_problem(problem_path, domain)
    ok, why, value = validate_with_up(*up_files, result.plan)
    assert ok, why
    if metric is not None:
        assert value == metric  # unified-planning's metric includes the initial total-cost
    disagree = []
    for variant in _variants(result.plan):
        own = replay(domain, problem, variant)
        up_ok, _, up_value = validate_with_up(*up_files, variant)
        if own.valid != up_ok or (own.valid and metric is not None and own.metric != up_value):
            disagree.append((variant, own, up_ok, up_value))
    assert not disagree


def test_cost_is_recomputed_and_a_false_claim_is_rejected():
    domain_path, problem_path = _files("ferry")
    domain = load_domain(domain_path)
    problem = load_problem(problem_path, domain)
    plan = tuple(GroundAction.parse(s) for s in (
        "(sail home p1)", "(board c1 p1)", "(sail p1 p2)", "(debark c1 p2)", "(board c2 p2)",
        "(sail p2 p1)", "(debark c2 p1)", "(sail p1 home)"))
    verdict = replay(domain, problem, plan, reported_cost=20)
    assert verdict.valid and verdict.cost == 20 and verdict.metric == 27
    fake = replay(domain, problem, plan, reported_cost=999)
    assert not fake.valid and "reported cost 999 != recomputed cost 20" in fake.reason


def test_failures_name_step_and_unmet_condition():
    domain_path, problem_path = _files("power")
    domain = load_domain(domain_path)
    problem = load_problem(problem_path, domain)
    early = (GroundAction("close", ("source", "n1")), GroundAction("close", ("n1", "n2")))
    verdict = replay(domain, problem, early)  # n4 is fed and faulty: unsafe
    assert not verdict.valid and verdict.step == 1
    assert verdict.reason == "unmet precondition (not (unsafe))"
    verdict = replay(domain, problem, (GroundAction("close", ("source", "n1")),
                                       GroundAction("repair", ("n4",))))
    assert verdict.step == 1 and verdict.reason == "unmet precondition (isolated n4)"
    goal = replay(domain, problem, ())
    assert not goal.valid and goal.reason == "goal not reached: (fed n3) (fed n4)"


def test_forall_failure_names_the_counterexample():
    domain_path, problem_path = _files("briefcase")
    domain = load_domain(domain_path)
    problem = load_problem(problem_path, domain)
    plan = tuple(GroundAction.parse(s) for s in (
        "(toggle-lock)", "(put-in paper home)", "(move home office)", "(put-in key office)",
        "(move office bank)"))
    verdict = replay(domain, problem, plan)
    assert not verdict.valid
    assert verdict.reason.startswith("goal not reached: (not (in key)) (forall fails for ?t=key)")


def test_wrongly_typed_or_unknown_steps_are_invalid_not_errors():
    domain_path, problem_path = _files("ferry")
    domain = load_domain(domain_path)
    problem = load_problem(problem_path, domain)
    cases = {
        (GroundAction("sail", ("c1", "p1")),): "c1 is a car, parameter ?a needs a port",
        (GroundAction("board", ("c1",)),): "board takes 2 arguments, got 1",
        (GroundAction("fly", ()),): "unknown action 'fly'",
        (GroundAction("sail", ("home", "mars")),): "unknown object 'mars'",
    }
    for plan, reason in cases.items():
        verdict = replay(domain, problem, plan)
        assert not verdict.valid and verdict.step == 0 and verdict.reason == reason


def test_conditional_effects_read_the_state_before_the_action():
    domain_path, problem_path = _files("briefcase")
    domain = load_domain(domain_path)
    problem = load_problem(problem_path, domain)
    twice = (GroundAction("toggle-lock", ()), GroundAction("toggle-lock", ()),
             GroundAction("move", ("home", "office")))
    verdict = replay(domain, problem, twice)  # unlocked, then locked again: cannot move
    assert verdict.step == 2 and verdict.reason == "unmet precondition (not (locked))"


@pytest.mark.parametrize("text,where,what", [
    ("(define (domain d)\n (:predicates (p))\n (:functions ()))", 3, "expected (function"),
    ("(define (domain d)\n (:predicates (p))\n (:durative-action a))", 3, ":durative-action"),
    ("(define (domain d) (:predicates (p))\n (:functions (f))\n (:action a :effect\n"
     " (and (p) (increase (f) 1))))", 4, "only (increase (total-cost) X)"),
    ("(define (domain d) (:predicates (p) (q))\n (:derived (p) (not (q)))\n"
     " (:derived (q) (not (p))))", 2, "not stratifiable"),
    ("(define (domain d) (:predicates (p))\n (:action a :precondition\n (> (f) 1)"
     " :effect (p)))", 3, "numeric condition"),
    ("(define (domain d) (:predicates (p ?x))\n (:action a :parameters (?x)\n"
     " :effect (p ?y)))", 3, "variable ?y is not bound"),
])
def test_constructs_outside_the_fragment_name_file_and_line(text, where, what):
    with pytest.raises(PlanningError) as err:
        parse_domain(text, "d.pddl")
    assert f"d.pddl:{where}:" in str(err.value) and what in str(err.value)


def test_problem_errors_name_file_and_line():
    domain = parse_domain("(define (domain d) (:predicates (p ?x)))", "d.pddl")
    with pytest.raises(PlanningError, match=r"p.pddl:2: unknown object 'b'"):
        parse_problem("(define (problem p) (:domain d) (:objects a)\n (:init (p b))"
                      " (:goal (p a)))", "p.pddl", domain)
    with pytest.raises(PlanningError, match=r"p.pddl:2: metric"):
        parse_problem("(define (problem p) (:domain d) (:objects a) (:init) (:goal (p a))\n"
                      " (:metric maximize (total-cost)))", "p.pddl", domain)


def test_cli_reports_clean_errors_for_bad_files(tmp_path, capsys):
    from agent.cli.main import main
    domain_path, problem_path = _files("ferry")
    latin = tmp_path / "latin.pddl"
    latin.write_bytes(domain_path.read_bytes().replace(b"; A ferry", b"; A f\xe9rry"))
    code = main(["plan", "--domain", str(latin), "--problem", str(problem_path), "--json"])
    err = capsys.readouterr().err
    assert code != 0 and f"{latin}:1: not UTF-8" in err and "Traceback" not in err


def test_cli_json_has_cost_and_metric(capsys):
    from agent.cli.main import main
    domain_path, problem_path = _files("ferry")
    assert main(["plan", "--domain", str(domain_path), "--problem", str(problem_path),
                 "--time-limit", "8", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "SOLVED" and out["valid"] and (out["cost"], out["metric"]) == (20, 27)


def test_recursive_axioms_on_a_long_chain_stay_fast():
    import time

    domain = load_domain(DATA / "power-domain.pddl")
    chain = ["source", *(f"n{i}" for i in range(1, 25))]
    links = " ".join(f"(link {a} {b})" for a, b in itertools.pairwise(chain))
    problem = parse_problem(f"(define (problem chain) (:domain power) (:objects "
                            f"{' '.join(chain[1:])} - node) (:init {links} (faulty n24)) "
                            "(:goal (and (fed n23) (not (unsafe)))))", "chain.pddl", domain)
    plan = [GroundAction("close", pair) for pair in itertools.pairwise(chain[:-1])]
    start = time.perf_counter()
    verdict = replay(domain, problem, plan)
    assert verdict.valid and verdict.cost == 23
    assert time.perf_counter() - start < 5.0  # 0.4 s on an idle core
    bad = replay(domain, problem, [*plan, GroundAction("close", ("n23", "n24"))])
    assert bad.valid is False and "goal not reached: (not (unsafe))" in bad.reason


def test_a_quantifier_variable_shadows_an_outer_one():
    domain = parse_domain("(define (domain s) (:predicates (link ?x ?y) (q ?x) (r ?y))\n"
                          " (:derived (r ?y) (and (exists (?m) (link ?m ?y))\n"
                          "   (exists (?m) (and (q ?m) (link ?y ?m))))))", "s.pddl")
    problem = parse_problem("(define (problem s) (:domain s) (:objects a b c)"
                            " (:init (link a c) (q b) (link c b)) (:goal (r c)))", "s.pddl",
                            domain)
    assert replay(domain, problem, ()).valid


def test_all_features_in_one_pair_solve_with_cost_the_sum_and_metric_beside_it(capsys):
    from agent.cli.main import main
    domain_path, problem_path = _files("combo")
    assert main(["plan", "--domain", str(domain_path), "--problem", str(problem_path),
                 "--time-limit", "8", "--json"]) == 0
    captured = capsys.readouterr()
    out = json.loads(captured.out)
    assert out["status"] == "SOLVED" and out["valid"] and "Traceback" not in captured.err
    dom = load_domain(domain_path)
    prob = load_problem(problem_path, dom)
    fixed = {"load": 1, "unload-all": 2, "open-gate": 5}
    steps = [s.strip("()").split() for s in out["plan"]]
    total = sum(fixed.get(name) or prob.fluents[("dist", *args[1:])] for name, *args in steps)
    assert out["cost"] == total and out["metric"] == total + 10
    plan = tuple(GroundAction(name, tuple(args)) for name, *args in steps)
    assert replay(dom, prob, plan).cost == total
    gates = [i for i, s in enumerate(plan) if s.name == "open-gate"]
    broken = replay(dom, prob, plan[:gates[0]] + plan[gates[0] + 1:])
    assert not broken.valid and "reachable" in broken.reason
