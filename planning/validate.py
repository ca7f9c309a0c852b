"""Plan validation: replay a plan on the parsed task, check every step, the goal and the cost.

An exact validator of our own over `planning.pddl_model` (the fragment Fast
Downward's translator reads: ADL conditions, conditional and universal effects,
derived predicates, `=`, constants, types, action costs). unified-planning
serves only as an independent cross-check in the tests: importing it costs
about 2.6 s per process, a replay here a millisecond for a 150-step STRIPS plan.

Semantics (PDDL and Fast Downward): closed world; derived predicates are
evaluated to their stratified fixpoint in every state; an action applies when
its precondition holds; all effect conditions are evaluated in the state before
the action, then deletes are applied, then adds (an atom both deleted and added
stays true). Cost: with `(:metric minimize (total-cost))` each action adds its
constant or the `:init` value of its function term (an undefined term makes the
plan invalid; Fast Downward has no such action), an action without `increase`
adds 0; without a metric each action costs 1. `cost` is that sum, which is what
Fast Downward writes as `; cost = N`; `metric` is the initial `total-cost` plus
the sum. A rejected plan names the 0-based step, the action and the unmet part
of the condition, the unreached part of the goal, or reported vs recomputed cost.
A step with unknown names or wrongly typed arguments is invalid, not an error.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from planning.axioms import derive, without_derived
from planning.pddl_eval import Facts, Universe, bindings, explain, ground, holds
from planning.pddl_formula import conjuncts
from planning.pddl_model import Domain, Problem, load_domain, load_problem
from planning.plan import GroundAction


@dataclass(frozen=True)
class ValidationResult:
    """The verdict on one plan."""

    valid: bool
    cost: int | None  # sum of action costs (None when replay stopped early)
    reason: str = ""  # empty when valid
    step: int | None = None  # 0-based index of the failing step
    action: GroundAction | None = None
    metric: int | None = None  # initial total-cost + cost, with a metric

    def __bool__(self) -> bool:
        return self.valid


def universe(domain: Domain, problem: Problem) -> Universe:
    """The objects (constants included) and types quantifiers range over."""
    return Universe({**domain.constants, **problem.objects}, domain.types,
                    set(domain.predicates))


def initial_facts(domain: Domain, problem: Problem, uni: Universe) -> Facts:
    """The initial state with its derived atoms."""
    facts: Facts = {}
    for atom in problem.init:
        facts.setdefault(atom[0], set()).add(atom[1:])
    facts = without_derived(facts, domain.derived)
    derive(domain.strata, facts, uni)
    return facts


def _bind(domain: Domain, uni: Universe, step: GroundAction) -> dict[str, str] | str:
    """The parameter binding of `step`, or why it is malformed."""
    schema = domain.actions.get(step.name)
    if schema is None:
        return f"unknown action {step.name!r}"
    if len(step.args) != len(schema.params):
        return f"{step.name} takes {len(schema.params)} arguments, got {len(step.args)}"
    binding: dict[str, str] = {}
    for (var, typ), arg in zip(schema.params, step.args, strict=True):
        if arg not in uni.objects:
            return f"unknown object {arg!r}"
        if not uni.is_a(arg, typ):
            return f"{arg} is a {uni.objects[arg]}, parameter {var} needs a {typ}"
        binding[var] = arg
    return binding


def replay(domain: Domain, problem: Problem, plan: tuple[GroundAction, ...] | list[GroundAction],
           reported_cost: int | None = None) -> ValidationResult:
    """Validate `plan` on `problem`; compare with `reported_cost` when given."""
    uni = universe(domain, problem)
    derived = domain.derived
    facts = initial_facts(domain, problem, uni)
    cost = 0
    for index, step in enumerate(plan):
        binding = _bind(domain, uni, step)
        if isinstance(binding, str):
            return ValidationResult(False, None, binding, index, step)
        schema = domain.actions[step.name]
        if not holds(schema.pre, facts, binding, uni):
            return ValidationResult(False, None, "unmet precondition "
                                    f"{explain(schema.pre, facts, binding, uni)}", index, step)
        if isinstance(schema.cost, int):
            cost += schema.cost
        elif schema.cost is not None:
            term = (schema.cost.pred, *ground(schema.cost, binding))
            if term not in problem.fluents:
                return ValidationResult(False, None, "cost term (" + " ".join(term)
                                        + ") is undefined in :init", index, step)
            cost += problem.fluents[term]
        adds: list[tuple[str, tuple[str, ...]]] = []
        dels: list[tuple[str, tuple[str, ...]]] = []
        for rule in schema.effects:
            for b in bindings(conjuncts(rule.condition), binding, rule.params, facts, uni):
                (adds if rule.positive else dels).append((rule.atom.pred, ground(rule.atom, b)))
        nxt = without_derived(facts, derived)
        for pred, args in dels:
            nxt.get(pred, set()).discard(args)
        for pred, args in adds:
            nxt.setdefault(pred, set()).add(args)
        if derived:
            derive(domain.strata, nxt, uni)
        facts = nxt
    if not problem.metric:
        cost = len(plan)  # without a metric every action costs 1 (as in Fast Downward)
    metric = problem.init_cost + cost if problem.metric else None
    if not holds(problem.goal, facts, {}, uni):
        missing = [explain(g, facts, {}, uni) for g in conjuncts(problem.goal)
                   if not holds(g, facts, {}, uni)]
        return ValidationResult(False, cost, "goal not reached: " + " ".join(missing),
                                len(plan), None, metric)
    if reported_cost is not None and reported_cost != cost:
        return ValidationResult(False, cost, f"reported cost {reported_cost} != recomputed "
                                f"cost {cost}", None, None, metric)
    return ValidationResult(True, cost, metric=metric)


def validate_files(domain_path: Path, problem_path: Path,
                   plan: tuple[GroundAction, ...] | list[GroundAction],
                   reported_cost: int | None = None) -> ValidationResult:
    """Parse both files and validate; malformed files raise PlanningError (file:line)."""
    domain = load_domain(domain_path)
    return replay(domain, load_problem(problem_path, domain), plan, reported_cost)
