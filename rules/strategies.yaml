# Strategies by name: how goals are expanded (planner | rules), the .clp files loaded after
# rules/core (paths relative to rules/), and parameters asserted as (strategy-param) facts.
# Adding a strategy = adding a .clp file under strategies/ and an entry here.
replan-on-failure:
  description: the 2016 behaviour; any failed action aborts the plan, replan from the beliefs
  expansion: planner
  files: [strategies/replan-on-failure.clp]
  params: {max-goals: 10}
retry-then-replan:
  description: retry a failed action N times (re-perceive before a pick), then replan
  expansion: planner
  files: [strategies/replan-on-failure.clp, strategies/retry-then-replan.clp]
  params: {max-goals: 10, max-retries: 2}
replan-on-mismatch:
  description: replan as soon as an observation contradicts a belief a remaining action needs
  expansion: planner
  files: [strategies/replan-on-failure.clp, strategies/replan-on-mismatch.clp]
  params: {max-goals: 10}
give-up-after-k:
  description: replan on failure; after K failures involving an object, give it up
  expansion: planner
  files: [strategies/replan-on-failure.clp, strategies/give-up-after-k.clp]
  params: {max-goals: 10, give-up-after: 3}
rules-only:
  description: no planner; rules choose the next action greedily (Carologistics style)
  expansion: rules
  files: [strategies/rules-only.clp, strategies/give-up-after-k.clp]
  params: {max-goals: 10, give-up-after: 3, max-actions: 200}
revalidate-suffix:
  description: after a failure or mismatch, simulate the remaining plan; continue, splice one local repair, or replan; an object that failed give-up-after times is left out
  expansion: planner
  files: [strategies/replan-on-failure.clp, strategies/give-up-after-k.clp, strategies/revalidate-suffix.clp]
  params: {max-goals: 10, max-repairs: 2, give-up-after: 3}
learned-costs:
  description: replan on failure, planning with expected costs learned from the experience counts (moves per place, manipulation per place and type, Beta prior); the planner chooses instances
  expansion: planner
  files: [strategies/replan-on-failure.clp, strategies/learned-costs.clp]
  params: {max-goals: 10, cost-model: expected, failure-cost: 10, planner-config: cost-aware,
           replan-config: cost-aware, large-config: bounded, large-objects: 10}
revalidate-learned:
  description: hybrid; revalidate-suffix's local repairs for cheap recoveries, the planner with learned expected costs only when no repair works
  expansion: planner
  files: [strategies/replan-on-failure.clp, strategies/give-up-after-k.clp, strategies/revalidate-suffix.clp,
          strategies/learned-costs.clp]
  params: {max-goals: 10, max-repairs: 2, give-up-after: 3, cost-model: expected, failure-cost: 10,
           planner-config: cost-aware, replan-config: cost-aware, large-config: bounded,
           large-objects: 10}
