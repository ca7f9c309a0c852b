# Fault profiles of the simulation (sim/faults.py). Every rate is a probability in 0..1.
#   perception_miss      per visible object per perceive call: not reported
#   misclassification    per reported object: reported with another standard type
#   pose_noise_m         std dev (m) of the Gaussian x / y noise on a reported pose
#   pose_noise_yaw       std dev (rad) of the Gaussian yaw noise
#   grasp_slip           per grasp: the grasp breaks during the following lift or drive
#   platform_drop_per_m  per staged object per metre driven: it falls off the platform
#   blocked_path         per base goal: an obstacle appears on the path (removed after
#                        blocked_duration_s sim seconds)
#   object_moved         per base goal: someone moves one object the robot has not handled
#                        yet from another table
#   places               place-dependent rates, PLACE: {fault: rate}, overriding the rates
#                        above at that place, for grasp_slip (where the object is grasped),
#                        perception_miss (where it is perceived) and blocked_path (the base
#                        goal the path leads to); the learned-costs profiles below use it
profiles:
  none:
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
    perception_miss: 0.15
    misclassification: 0.08
    pose_noise_m: 0.008
    pose_noise_yaw: 0.10
    grasp_slip: 0.15
    platform_drop_per_m: 0.02
    blocked_path: 0.15
    blocked_duration_s: 30.0
    object_moved: 0.08
  # Place-dependent profiles (issue 13: failure-aware costs learned from experience).
  # Nothing fails anywhere except at S2, which appears in every bench-5 task.
  blocked-s2:      # 40 % of the drives to S2 meet an obstacle (30 s)
    blocked_duration_s: 30.0
    places:
      S2: {blocked_path: 0.4}
  grasp-s2:        # 40 % of the grasps at S2 slip during the lift or the transfer
    places:
      S2: {grasp_slip: 0.4}
