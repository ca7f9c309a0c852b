"""Skills: one small state machine per PDDL action, ticked once per simulation step.

For the episode loop:

    from skills.registry import create
    skill = create(request.action, world)        # set up on the world's perception memory
    skill.initialise(request.args)               # the ground action's PDDL arguments
    while skill.update() is Status.RUNNING:      # once per sim step, never blocks
        world.step()
    out = skill.outcome                           # SkillOutcome
    out.to_result(request.id)                     # domains.skill_contract.SkillResult
    out.observations.objects_at                   # perceive: (Seen(type, pose, pixels), ...)
    out.observations.holding                      # type in the gripper or None
    out.observations.platform                     # slot -> type or None

`skill.stop()` preempts (FAILED PREEMPTED). Reason codes: `skills.base.REASONS`
(the fact base's codes first). `skills.runner.run_skill` runs one skill to the end.
"""
