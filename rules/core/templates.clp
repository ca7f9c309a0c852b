;;; templates.clp -- the fact vocabulary of the knowledge base (loaded first).
;;; Vocabulary of the CLIPS Executive (Niemueller et al., ICAPS 2019): goals, plans,
;;; plan actions; world facts mirror PDDL atoms as generic wm-facts.

;;; ---- the action model, loaded from the PDDL domain file (agent/kb/pddl_facts.py) ----
;;; Literal args: an INTEGER k is the k-th operator parameter, a SYMBOL is a constant.
(deftemplate domain-operator
  (slot name (type SYMBOL))
  (multislot param-names (type SYMBOL))
  (multislot param-types (type SYMBOL)))

(deftemplate domain-precondition
  (slot operator (type SYMBOL))
  (slot predicate (type SYMBOL))
  (multislot args)
  (slot negated (type SYMBOL) (allowed-symbols FALSE TRUE)))

(deftemplate domain-effect
  (slot operator (type SYMBOL))
  (slot predicate (type SYMBOL))
  (multislot args)
  (slot negated (type SYMBOL) (allowed-symbols FALSE TRUE)))

(deftemplate domain-cost
  (slot operator (type SYMBOL))
  (slot value (type NUMBER) (default 0))
  (slot function (type SYMBOL) (default nil))
  (multislot args))

;;; ---- beliefs ----
;;; One PDDL atom, e.g. (wm-fact (predicate on) (args r20-1 s1)).
(deftemplate wm-fact
  (slot predicate (type SYMBOL))
  (multislot args (type SYMBOL)))

;;; A PDDL object: type is the PDDL type, kind the catalogue type (R20, M20_100, ...).
(deftemplate domain-object
  (slot name (type SYMBOL))
  (slot type (type SYMBOL))
  (slot kind (type SYMBOL) (default nil)))

;;; Navigation cost between two locations (the planner's path-length).
(deftemplate path-length
  (slot from (type SYMBOL))
  (slot to (type SYMBOL))
  (slot cost (type NUMBER)))

;;; LOST: not where we believed and not seen elsewhere; GIVEN-UP: K failures (give-up-after-K).
(deftemplate object-status
  (slot name (type SYMBOL))
  (slot status (type SYMBOL) (allowed-symbols LOST GIVEN-UP)))

(deftemplate object-failures
  (slot object (type SYMBOL))
  (slot count (type INTEGER) (default 0)))

;;; ---- the task ----
(deftemplate task
  (slot kind (type SYMBOL))
  (slot spec (type STRING) (default ""))
  (slot state (type SYMBOL) (allowed-symbols RUNNING COMPLETED PARTIAL FAILED) (default RUNNING))
  (slot message (type STRING) (default "")))

;;; One object to deliver: any object of kind object-type on place (inserted into `into`).
;;; obj pins it to one instance; assigned is the instance a plan (or the rules) chose;
;;; achieved-by is the instance that satisfied it.
(deftemplate task-goal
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
;;; facing heading (heading-n/e/s/w), for pause (pause-1/2/3). visited-by is the align_base
;;; plan action that visited it.
(deftemplate task-waypoint
  (slot index (type INTEGER))
  (slot place (type SYMBOL))
  (slot heading (type SYMBOL))
  (slot pause (type SYMBOL))
  (slot visited-by (type INTEGER SYMBOL) (default nil))
  (slot state (type SYMBOL) (allowed-symbols OPEN VISITED) (default OPEN)))

;;; A location a SEARCH goal has looked at in the current round (core/search.clp).
(deftemplate search-visit
  (slot location (type SYMBOL)))

;;; How many search tours have been started (at most the param max-search-rounds).
(deftemplate search-round
  (slot n (type INTEGER) (default 0)))

;;; Present while the executor has reported a skill result but not yet the sensor
;;; readings taken after it: the rules apply the result and the action's effects, but
;;; select no goal and dispatch no action until the readings are in (Executive.report).
(deftemplate sensing-pending)

;;; ---- strategy ----
(deftemplate strategy
  (slot name (type SYMBOL))
  (slot expansion (type SYMBOL) (allowed-symbols planner rules)))

(deftemplate strategy-param
  (slot name (type SYMBOL))
  (slot value))

;;; ---- goals and plans (CLIPS Executive) ----
(deftemplate goal
  (slot id (type INTEGER))
  (slot class (type SYMBOL) (default TRANSPORT))
  (slot mode (type SYMBOL)
        (allowed-symbols FORMULATED SELECTED EXPANDED COMMITTED DISPATCHED FINISHED
                         EVALUATED RETRACTED)
        (default FORMULATED))
  (slot outcome (type SYMBOL) (allowed-symbols UNKNOWN COMPLETED FAILED REJECTED)
        (default UNKNOWN))
  (slot parent (type INTEGER SYMBOL) (default nil))
  (slot message (type STRING) (default "")))

(deftemplate plan
  (slot id (type INTEGER))
  (slot goal-id (type INTEGER))
  (slot incremental (type SYMBOL) (allowed-symbols FALSE TRUE) (default FALSE))
  (slot cost (type NUMBER) (default 0)))

(deftemplate plan-action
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

;;; A precondition literal of a plan action, grounded with its parameter values.
(deftemplate pa-precondition
  (slot action-id (type INTEGER))
  (slot predicate (type SYMBOL))
  (multislot args (type SYMBOL))
  (slot negated (type SYMBOL) (allowed-symbols FALSE TRUE)))

;;; ---- the execution interface (domains/skill_contract.py) ----
;;; Out: a skill to run. In: its result, and sensor observations.
(deftemplate skill-request
  (slot id (type INTEGER))
  (slot action-name (type SYMBOL))
  (multislot args (type SYMBOL))
  (slot plan-action-id (type INTEGER))
  (slot goal-id (type INTEGER)))

;;; reason: NONE, GRASP_FAILED, OBJECT_NOT_PERCEIVED, NAV_BLOCKED, ... (a SYMBOL)
(deftemplate skill-result
  (slot id (type INTEGER))
  (slot outcome (type SYMBOL) (allowed-symbols SUCCEEDED FAILED))
  (slot reason (type SYMBOL) (default NONE))
  (slot message (type STRING) (default "")))

;;; platform-contents: objects now on the rear platform (location unused);
;;; objects-at: objects seen at location by perception.
(deftemplate observation
  (slot id (type INTEGER))
  (slot kind (type SYMBOL) (allowed-symbols platform-contents objects-at gripper-contents))
  (slot location (type SYMBOL) (default nil))
  (multislot objects (type SYMBOL)))

;;; A belief an observation contradicted (and that the monitor removed): MISSING or MOVED.
(deftemplate belief-mismatch
  (slot id (type INTEGER))
  (slot kind (type SYMBOL) (allowed-symbols MISSING MOVED))
  (slot predicate (type SYMBOL))
  (multislot args (type SYMBOL))
  (slot goal-id (type INTEGER SYMBOL) (default nil))
  (slot handled (type SYMBOL) (allowed-symbols FALSE TRUE) (default FALSE)))
