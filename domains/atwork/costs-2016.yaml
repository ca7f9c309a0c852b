# Integer navigation costs the 2016 work gave its planner (experiments-2016.md):
# path lengths from the global planner rounded and offset by 1; a location to itself 100.
# Symmetric except the one asymmetric entry of the original listing (S5->S1 is 6, S1->S5 is 7).
# The reference problem: robot at START, o1 on S1, o2 on S4, o3 on S2, all three to S5: cost 31.
locations: [START, S1, S2, S3, S4, S5, S6]
self_cost: 100
symmetric:
  START: {S1: 3, S2: 4, S3: 7, S4: 7, S5: 7, S6: 7}
  S1: {S2: 4, S3: 7, S4: 7, S5: 7, S6: 7}
  S2: {S3: 7, S4: 7, S5: 6, S6: 6}
  S3: {S4: 2, S5: 3, S6: 4}
  S4: {S5: 2, S6: 3}
  S5: {S6: 2}
overrides:  # directed entries that differ from the symmetric table
  - [S5, S1, 6]
reference_problem:
  robot_at: START
  objects_on: {o1: S1, o2: S4, o3: S2}
  goal_place: S5
  optimal_cost: 31
