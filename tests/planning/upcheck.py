"""unified-planning as an independent validator, for cross-checks in the tests only.

Importing unified-planning costs about 2.6 s, so the command path never does;
the tests compare the own validator's verdict and cost with this one's.
"""

from __future__ import annotations

import warnings
from pathlib import Path

from domains.errors import PlanningError
from planning.plan import GroundAction


def validate_with_up(domain_path: Path, problem_path: Path,
                     plan: tuple[GroundAction, ...] | list[GroundAction]
                     ) -> tuple[bool, str, float | None]:
    """(valid, reason, metric value) according to unified-planning's sequential validator."""
    from unified_planning.engines.results import ValidationResultStatus
    from unified_planning.io import PDDLReader
    from unified_planning.plans import ActionInstance, SequentialPlan
    from unified_planning.shortcuts import PlanValidator, get_environment

    env = get_environment()
    env.credits_stream = None
    env.error_used_name = False  # atwork names objects like their types (gripper)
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
    value = None
    if res.metric_evaluations:
        value = float(next(iter(res.metric_evaluations.values())))
    return res.status == ValidationResultStatus.VALID, str(res.reason or ""), value
