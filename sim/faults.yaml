# Fault profiles of the simulation (sim/faults.py). Every rate is a probability in 0..1.
#   perception_miss      per visible object per perceive call: not reported
#   misclassification    per reported object: reported with another standard type
#   pose_noise_m         std dev (m) of the Gaussian x / y noise on a reported pose
#   pose_noise_yaw       std dev (rad) of the Gaussian yaw noise
#   grasp_slip           per grasp: the grasp breaks during the following lift or drive
#   platform_drop_per_m  per staged object per metre driven: it falls off the platform
#   platform_drop_per_extra_m  added to that rate for every other object on the platform
#                        (a full platform is riskier: carrying fewer objects per trip is a
#                        choice that matters)
#   blocked_path         per base goal: an obstacle appears on the path (removed after
#                        blocked_duration_s sim seconds)
#   object_moved         per base goal: someone moves one object the robot has not handled
#                        yet from another table
#   places               place-dependent rates, PLACE: {fault: rate}, overriding the rates
#                        above at that place, for grasp_slip (where the object is grasped),
#                        perception_miss (where it is perceived) and blocked_path (the base
#                        goal the path leads to); the learned-costs profiles below use it
# `description` is the one line `bench strategies --list-faults` shows.
# Mixed profiles (none, light, moderate, harsh) set every fault; family profiles
# (<family>-low / -moderate / -high) set one family's faults alone, at the rates of the
# mixed light / moderate / harsh profile (transport adds the load-dependent drop), so
# `moderate` is every family at its moderate rate at once (transport without the load term).
profiles:
  none:
    description: "no faults"
    perception_miss: 0.0
    misclassification: 0.0
    pose_noise_m: 0.0
    pose_noise_yaw: 0.0
    grasp_slip: 0.0
    platform_drop_per_m: 0.0
    blocked_path: 0.0
    blocked_duration_s: 30.0
    object_moved: 0.0
  light:
    description: "every fault family at a low rate (mixed)"
    perception_miss: 0.02
    misclassification: 0.01
    pose_noise_m: 0.002
    pose_noise_yaw: 0.02
    grasp_slip: 0.02
    platform_drop_per_m: 0.002
    blocked_path: 0.02
    blocked_duration_s: 30.0
    object_moved: 0.01
  moderate:
    description: "every fault family at a moderate rate (mixed)"
    perception_miss: 0.05
    misclassification: 0.03
    pose_noise_m: 0.004
    pose_noise_yaw: 0.05
    grasp_slip: 0.05
    platform_drop_per_m: 0.005
    blocked_path: 0.05
    blocked_duration_s: 30.0
    object_moved: 0.03
  harsh:
    description: "every fault family at a high rate (mixed)"
    perception_miss: 0.15
    misclassification: 0.08
    pose_noise_m: 0.008
    pose_noise_yaw: 0.10
    grasp_slip: 0.15
    platform_drop_per_m: 0.02
    blocked_path: 0.15
    blocked_duration_s: 30.0
    object_moved: 0.08
  perception-low:
    description: "perception alone, low: objects missed, misclassified and seen with pose noise"
    perception_miss: 0.02
    misclassification: 0.01
    pose_noise_m: 0.002
    pose_noise_yaw: 0.02
  perception-moderate:
    description: "perception alone, moderate: objects missed, misclassified and seen with pose noise"
    perception_miss: 0.05
    misclassification: 0.03
    pose_noise_m: 0.004
    pose_noise_yaw: 0.05
  perception-high:
    description: "perception alone, high: objects missed, misclassified and seen with pose noise"
    perception_miss: 0.15
    misclassification: 0.08
    pose_noise_m: 0.008
    pose_noise_yaw: 0.1
  grasp-low:
    description: "grasp alone, low: grasps that slip during the lift or the drive"
    grasp_slip: 0.02
  grasp-moderate:
    description: "grasp alone, moderate: grasps that slip during the lift or the drive"
    grasp_slip: 0.05
  grasp-high:
    description: "grasp alone, high: grasps that slip during the lift or the drive"
    grasp_slip: 0.15
  transport-low:
    description: "transport alone, low: objects falling off the platform while driving, likelier the fuller it is"
    platform_drop_per_m: 0.002
    platform_drop_per_extra_m: 0.002
  transport-moderate:
    description: "transport alone, moderate: objects falling off the platform while driving, likelier the fuller it is"
    platform_drop_per_m: 0.005
    platform_drop_per_extra_m: 0.005
  transport-high:
    description: "transport alone, high: objects falling off the platform while driving, likelier the fuller it is"
    platform_drop_per_m: 0.02
    platform_drop_per_extra_m: 0.015
  navigation-low:
    description: "navigation alone, low: obstacles appearing on the path for 30 s"
    blocked_path: 0.02
    blocked_duration_s: 30.0
  navigation-moderate:
    description: "navigation alone, moderate: obstacles appearing on the path for 30 s"
    blocked_path: 0.05
    blocked_duration_s: 30.0
  navigation-high:
    description: "navigation alone, high: obstacles appearing on the path for 30 s"
    blocked_path: 0.15
    blocked_duration_s: 30.0
  world-change-low:
    description: "world-change alone, low: someone moves an object the robot has not handled to another table"
    object_moved: 0.01
  world-change-moderate:
    description: "world-change alone, moderate: someone moves an object the robot has not handled to another table"
    object_moved: 0.03
  world-change-high:
    description: "world-change alone, high: someone moves an object the robot has not handled to another table"
    object_moved: 0.08
  # Place-dependent profiles (issue 13: failure-aware costs learned from experience).
  # Nothing fails anywhere except at S2, which appears in every bench-5 task.
  blocked-s2:
    description: "place-dependent: 40 % of the drives to S2 meet an obstacle (30 s), nothing else fails"
    blocked_duration_s: 30.0
    places:
      S2: {blocked_path: 0.4}
  grasp-s2:
    description: "place-dependent: 40 % of the grasps at S2 slip during the lift or the drive, nothing else fails"
    places:
      S2: {grasp_slip: 0.4}
