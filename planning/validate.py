"""Plan validation: replay a plan on the ground STRIPS task and check goals and cost.

Choice: an exact validator of our own over the parsed PDDL (`planning.pddl_model`),
with unified-planning's `SequentialPlanValidator` as an independent cross-check
in the tests (`validate_with_up`). Reasons: importing unified-planning costs about
2.6 s per process and a validation 0.05-0.3 s, while the knowledge base's replan
target is < 150 ms for the whole plan call; our replay of a 150-step plan takes
about a millisecond. Its semantics are simple enough to be exact: closed world,
an action applies when every positive precondition atom holds and no negated one
does (`=` compares objects), deletes are applied before adds (PDDL's and Fast
Downward's order), the cost is the constant or the `:init` value of the function
term, an undefined term is an error (Fast Downward would have dropped that action).
Problems outside the STRIPS fragment raise `UnsupportedPDDL`; callers then use
`validate_with_up`.

A rejected plan names the failing step (0-based), the action and the unmet
precondition, the unreached goal atoms, or the reported vs recomputed cost.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from domains.errors import PlanningError
from planning.pddl_model import Atom, Domain, Literal, Problem, load_domain, load_problem
from planning.plan import GroundAction


@dataclass(frozen=True)
class ValidationResult:
    """The verdict on one plan."""

    valid: bool
    cost: int | None  # recomputed cost (None when replay stopped early)
    reason: str = ""  # empty when valid
    step: int | None = None  # 0-based index of the failing step
    action: GroundAction | None = None

    def __bool__(self) -> bool:
        return self.valid


def _fmt(atom: Atom) -> str:
    return "(" + " ".join(atom) + ")"


def _literal_text(lit: Literal, atom: Atom) -> str:
    return _fmt(atom) if lit.positive else f"(not {_fmt(atom)})"


def replay(domain: Domain, problem: Problem, plan: tuple[GroundAction, ...] | list[GroundAction],
           reported_cost: int | None = None) -> ValidationResult:
    """Validate `plan` on `problem`; compare with `reported_cost` when given."""
    objects = {**domain.constants, **problem.objects}
    state: set[Atom] = set(problem.init)
    cost = problem.init_cost
    for index, step in enumerate(plan):
        schema = domain.actions.get(step.name)
        if schema is None:
            return ValidationResult(False, None, f"unknown action {step.name!r}", index, step)
        if len(step.args) != len(schema.params):
            return ValidationResult(False, None, f"{step.name} takes {len(schema.params)} "
                                    f"arguments, got {len(step.args)}", index, step)
        binding: dict[str, str] = {}
        for (var, typ), arg in zip(schema.params, step.args, strict=True):
            if arg not in objects:
                return ValidationResult(False, None, f"unknown object {arg!r}", index, step)
            if not domain.is_subtype(objects[arg], typ):
                return ValidationResult(False, None, f"{arg} is a {objects[arg]}, parameter "
                                        f"{var} needs a {typ}", index, step)
            binding[var] = arg

        def ground(atom: Atom, b: dict[str, str] = binding) -> Atom:
            return (atom[0], *(b.get(t, t) for t in atom[1:]))

        for lit in schema.pre:
            atom = ground(lit.atom)
            holds = atom[1] == atom[2] if atom[0] == "=" else atom in state
            if holds != lit.positive:
                return ValidationResult(False, None, "unmet precondition "
                                        f"{_literal_text(lit, atom)}", index, step)
        if schema.cost is not None:
            if isinstance(schema.cost, int):
                cost += schema.cost
            else:
                term = ground(schema.cost)
                if term not in problem.fluents:
                    return ValidationResult(False, None, f"cost term {_fmt(term)} is undefined",
                                            index, step)
                cost += problem.fluents[term]
        state.difference_update(ground(a) for a in schema.delete)
        state.update(ground(a) for a in schema.add)
    missing = [_literal_text(g, g.atom) for g in problem.goal
               if (g.atom in state) != g.positive]
    if missing:
        return ValidationResult(False, cost, "goal not reached: " + " ".join(missing),
                                len(plan), None)
    if not problem.metric:
        cost = len(plan)  # without a metric every action costs 1 (as in Fast Downward)
    if reported_cost is not None and reported_cost != cost:
        return ValidationResult(False, cost, f"reported cost {reported_cost} != recomputed "
                                f"cost {cost}")
    return ValidationResult(True, cost)


def validate_files(domain_path: Path, problem_path: Path,
                   plan: tuple[GroundAction, ...] | list[GroundAction],
                   reported_cost: int | None = None) -> ValidationResult:
    """Parse both files and validate; malformed files raise PlanningError (file:line)."""
    return replay(load_domain(domain_path), load_problem(problem_path), plan, reported_cost)


def validate_with_up(domain_path: Path, problem_path: Path,
                     plan: tuple[GroundAction, ...] | list[GroundAction]) -> tuple[bool, str]:
    """Independent check with unified-planning (imported lazily, ~2.6 s the first time)."""
    from unified_planning.engines.results import ValidationResultStatus
    from unified_planning.io import PDDLReader
    from unified_planning.plans import ActionInstance, SequentialPlan
    from unified_planning.shortcuts import PlanValidator, get_environment

    env = get_environment()
    env.credits_stream = None
    env.error_used_name = False  # atwork names objects like their types (gripper)
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        upp = PDDLReader().parse_problem(str(domain_path), str(problem_path))
    steps = []
    for step in plan:
        try:
            action = upp.action(step.name)
            steps.append(ActionInstance(action, tuple(upp.object(a) for a in step.args)))
        except Exception as exc:  # UP raises its own error types for unknown names
            raise PlanningError(f"unified-planning cannot ground {step}: {exc}") from None
    with PlanValidator(name="sequential_plan_validator") as validator:
        res = validator.validate(upp, SequentialPlan(steps))
    return res.status == ValidationResultStatus.VALID, str(res.reason or "")
