;;; templates.clp -- the fact vocabulary of the knowledge base (loaded after saliences.clp).
;;; Vocabulary of the CLIPS Executive (Niemueller et al., ICAPS 2019): goals, plans,
;;; plan actions; world facts mirror PDDL atoms as generic wm-facts.

;;; ---- the action model, loaded from the PDDL domain file (agent/kb/pddl_facts.py) ----
;;; Literal args: an INTEGER k is the k-th operator parameter, a SYMBOL is a constant.
(deftemplate domain-operator
  "A PDDL operator of the domain file: parameter names and types."
  (slot name (type SYMBOL))
  (multislot param-names (type SYMBOL))
  (multislot param-types (type SYMBOL)))

(deftemplate domain-precondition
  "One precondition literal of an operator (args: INTEGER k = k-th parameter, SYMBOL = constant)."
  (slot operator (type SYMBOL))
  (slot predicate (type SYMBOL))
  (multislot args)
  (slot negated (type SYMBOL) (allowed-symbols FALSE TRUE)))

(deftemplate domain-effect
  "One effect literal of an operator (args as in domain-precondition)."
  (slot operator (type SYMBOL))
  (slot predicate (type SYMBOL))
  (multislot args)
  (slot negated (type SYMBOL) (allowed-symbols FALSE TRUE)))

(deftemplate domain-cost
  "The cost term of an operator: a constant value, or a function (path-length) of its args."
  (slot operator (type SYMBOL))
  (slot value (type NUMBER) (default 0))
  (slot function (type SYMBOL) (default nil))
  (multislot args))

;;; ---- beliefs ----
(deftemplate wm-fact
  "One believed PDDL atom, e.g. (wm-fact (predicate on) (args r20-1 s1))."
  (slot predicate (type SYMBOL))
  (multislot args (type SYMBOL)))

(deftemplate domain-object
  "A PDDL object: type is the PDDL type, kind the catalogue type (R20, M20_100, ...)."
  (slot name (type SYMBOL))
  (slot type (type SYMBOL))
  (slot kind (type SYMBOL) (default nil)))

(deftemplate path-length
  "Navigation cost between two locations (the planner's path-length)."
  (slot from (type SYMBOL))
  (slot to (type SYMBOL))
  (slot cost (type NUMBER)))

;;; LOST: not where we believed and not seen elsewhere; GIVEN-UP: K failures (give-up-after-K).
(deftemplate object-status
  "An object the agent no longer counts on: LOST (not where believed) or GIVEN-UP (K failures)."
  (slot name (type SYMBOL))
  (slot status (type SYMBOL) (allowed-symbols LOST GIVEN-UP)))

(deftemplate object-failures
  "How many failed or precondition-violated actions named this object."
  (slot object (type SYMBOL))
  (slot count (type INTEGER) (default 0)))

;;; ---- the task ----
(deftemplate task
  "The task being carried out, its final state and why it ended so."
  (slot kind (type SYMBOL))
  (slot spec (type STRING) (default ""))
  (slot state (type SYMBOL) (allowed-symbols RUNNING COMPLETED PARTIAL FAILED) (default RUNNING))
  (slot message (type STRING) (default "")))

;;; One object to deliver: any object of kind object-type on place (inserted into `into`).
;;; obj pins it to one instance; assigned is the instance a plan (or the rules) chose;
;;; achieved-by is the instance that satisfied it.
(deftemplate task-goal
  "One object to deliver: an object of kind object-type onto place (into a container)."
  (slot id (type INTEGER))
  (slot object-type (type SYMBOL))
  (slot place (type SYMBOL))
  (slot into (type SYMBOL) (default nil))
  (slot obj (type SYMBOL) (default nil))
  (slot assigned (type SYMBOL) (default nil))
  (slot achieved-by (type SYMBOL) (default nil))
  (slot state (type SYMBOL) (allowed-symbols OPEN ACHIEVED DROPPED UNACHIEVABLE) (default OPEN))
  (slot reason (type STRING) (default "")))

;;; One waypoint of a basic navigation task (BNT), visited in index order: stand at place,
;;; facing heading (heading-n/e/s/w), for pause (pause-1/2/3). planned-by is the align_base
;;; plan action of the current plan that is to visit it, visited-by the one that did.
(deftemplate task-waypoint
  "One waypoint of a basic navigation task (BNT), visited in index order."
  (slot index (type INTEGER))
  (slot place (type SYMBOL))
  (slot heading (type SYMBOL))
  (slot pause (type SYMBOL))
  (slot planned-by (type INTEGER SYMBOL) (default nil))
  (slot visited-by (type INTEGER SYMBOL) (default nil))
  (slot state (type SYMBOL) (allowed-symbols OPEN VISITED) (default OPEN)))

;;; The part of a long BNT not planned yet (core/navigation.clp): when waypoint trigger is
;;; VISITED, waypoint next is appended to plan plan-id after order, driving from from.
(deftemplate nav-horizon
  "Where a BNT plan continues: the next waypoint to append and when (navigation.clp)."
  (slot plan-id (type INTEGER))
  (slot goal-id (type INTEGER))
  (slot trigger (type INTEGER))
  (slot next (type INTEGER))
  (slot from (type SYMBOL))
  (slot order (type NUMBER)))

(deftemplate search-visit
  "A location a SEARCH goal has looked at in the current round (core/search.clp)."
  (slot location (type SYMBOL)))

(deftemplate search-round
  "How many search tours have been started (at most the param max-search-rounds)."
  (slot n (type INTEGER) (default 0)))

;;; Present while the executor has reported a skill result but not yet the sensor
;;; readings taken after it: the rules apply the result and the action's effects, but
;;; select no goal and dispatch no action until the readings are in (Executive.report).
(deftemplate sensing-pending
  "Barrier: a skill result is in, the sensor readings taken after it are not yet.")

;;; ---- strategy ----
(deftemplate strategy
  "The strategy this knowledge base runs and how it expands goals."
  (slot name (type SYMBOL))
  (slot expansion (type SYMBOL) (allowed-symbols planner rules)))

(deftemplate strategy-param
  "One parameter of the strategy (rules read it with (param NAME DEFAULT))."
  (slot name (type SYMBOL))
  (slot value))

;;; ---- goals and plans (CLIPS Executive) ----
(deftemplate goal
  "A CLIPS Executive goal and where it stands in the goal lifecycle."
  (slot id (type INTEGER))
  (slot class (type SYMBOL) (default TRANSPORT))
  (slot mode (type SYMBOL)
        (allowed-symbols FORMULATED SELECTED EXPANDED COMMITTED DISPATCHED FINISHED
                         EVALUATED RETRACTED)
        (default FORMULATED))
  (slot outcome (type SYMBOL) (allowed-symbols UNKNOWN COMPLETED FAILED REJECTED)
        (default UNKNOWN))
  ;; the goal whose plan this one replaces: a goal that FAILED (replan-on-failure.clp) or
  ;; COMPLETED with task goals still open (goals.clp); nil for the first goal. The planner
  ;; expands such a goal with the replan configuration (agent/kb/expansion.py).
  (slot replans (type INTEGER SYMBOL) (default nil))
  (slot message (type STRING) (default "")))

(deftemplate plan
  "A plan for a goal (incremental TRUE: rules add its actions one by one)."
  (slot id (type INTEGER))
  (slot goal-id (type INTEGER))
  (slot incremental (type SYMBOL) (allowed-symbols FALSE TRUE) (default FALSE))
  (slot cost (type NUMBER) (default 0)))

(deftemplate plan-action
  "One action of a plan and where it stands in the plan-action lifecycle."
  (slot id (type INTEGER))
  (slot plan-id (type INTEGER))
  (slot goal-id (type INTEGER))
  (slot order (type NUMBER))
  (slot action-name (type SYMBOL))
  (multislot param-values (type SYMBOL))
  (slot state (type SYMBOL)
        (allowed-symbols PENDING WAITING RUNNING EXECUTION-SUCCEEDED EXECUTION-FAILED
                         EFFECTS-APPLIED FINAL FAILED)
        (default PENDING))
  (slot grounded (type SYMBOL) (allowed-symbols FALSE TRUE) (default FALSE))
  (slot attempts (type INTEGER) (default 0))
  (slot skill-id (type INTEGER SYMBOL) (default nil))
  (slot failure-reason (type SYMBOL) (default nil))
  (slot message (type STRING) (default "")))

(deftemplate pa-precondition
  "A precondition literal of a plan action, grounded; holds: whether the beliefs satisfy it now."
  (slot action-id (type INTEGER))
  (slot predicate (type SYMBOL))
  (multislot args (type SYMBOL))
  (slot negated (type SYMBOL) (allowed-symbols FALSE TRUE))
  ;; kept up to date by rules (core/plan-execution.clp) while the action is PENDING or
  ;; WAITING; a WAITING action is dispatched when every one holds, and fails when one does not
  (slot holds (type SYMBOL) (allowed-symbols FALSE TRUE) (default FALSE)))

;;; ---- the execution interface (domains/skill_contract.py) ----
;;; Out: a skill to run. In: its result, and sensor observations.
(deftemplate skill-request
  "Out: run this skill for this plan action."
  (slot id (type INTEGER))
  (slot action-name (type SYMBOL))
  (multislot args (type SYMBOL))
  (slot plan-action-id (type INTEGER))
  (slot goal-id (type INTEGER)))

;;; reason: NONE, GRASP_FAILED, OBJECT_NOT_PERCEIVED, NAV_BLOCKED, ... (a SYMBOL)
(deftemplate skill-result
  "In: how a requested skill ended (reason: NONE, GRASP_FAILED, NAV_BLOCKED, ...)."
  (slot id (type INTEGER))
  (slot outcome (type SYMBOL) (allowed-symbols SUCCEEDED FAILED))
  (slot reason (type SYMBOL) (default NONE))
  (slot message (type STRING) (default "")))

;;; platform-contents: objects now on the rear platform (location unused);
;;; objects-at: objects seen at location by perception.
(deftemplate observation
  "In: a sensor reading (platform contents, objects at a location, gripper contents)."
  (slot id (type INTEGER))
  (slot kind (type SYMBOL) (allowed-symbols platform-contents objects-at gripper-contents))
  (slot location (type SYMBOL) (default nil))
  (multislot objects (type SYMBOL)))

(deftemplate belief-mismatch
  "A belief an observation contradicted and the monitor removed: MISSING or MOVED."
  (slot id (type INTEGER))
  (slot kind (type SYMBOL) (allowed-symbols MISSING MOVED))
  (slot predicate (type SYMBOL))
  (multislot args (type SYMBOL))
  (slot goal-id (type INTEGER SYMBOL) (default nil))
  (slot handled (type SYMBOL) (allowed-symbols FALSE TRUE) (default FALSE)))

;;; ---- plan repair (rules/strategies/revalidate-suffix.clp) ----
;; It records the path taken (CONTINUE: the remaining plan is still valid; RETRY, PERCEIVE,
;; SUBSTITUTE, FETCH, SKIP-LOST: a local repair spliced in; REPLAN: none worked) and how
;; many actions differ between the old and the new remaining plan (plan stability; a
;; REPLAN's count is in the trace's plan event, known only once the planner answered).
(deftemplate plan-repair
  "What a strategy did about one failure or belief mismatch of a plan."
  (slot id (type INTEGER))
  (slot goal-id (type INTEGER))
  (slot plan-id (type INTEGER))
  (slot trigger (type SYMBOL) (allowed-symbols FAILURE MISMATCH))
  (slot action-id (type INTEGER) (default 0))
  (slot path (type SYMBOL)
        (allowed-symbols CONTINUE RETRY PERCEIVE SUBSTITUTE FETCH SKIP-LOST REPLAN))
  (slot changed (type INTEGER) (default 0))
  (slot detail (type STRING) (default "")))

;;; ---- experience (rules/core/experience.clp, domains/experience.py) ----
;; kind is - when the action names no object; the counts are loaded from and saved to an
;; --experience file.
(deftemplate experience
  "How often action was dispatched at place on an object of kind, and how often it failed."
  (slot action (type SYMBOL))
  (slot place (type SYMBOL))
  (slot kind (type SYMBOL))
  (slot attempts (type INTEGER) (default 0))
  (slot failures (type INTEGER) (default 0)))
