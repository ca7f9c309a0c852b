"""Skills: one small state machine per PDDL action, ticked once per simulation step."""
