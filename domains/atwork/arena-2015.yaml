# The RoboCup@Work 2015 arena as used by the 2016 work (experiments-2016.md), extended.
#
# Frame: the map frame of the 2016 robot (metres, radians, yaw CCW from +x).
# - START, S1..S7, EXIT: navigation poses exactly as published (x, y, theta).
# - A navigation pose is where the base centre stands, facing its table: the table's
#   front edge is `standoff` metres ahead of the base centre (base half-length 0.29 m,
#   so about 6 cm between bumper and table), the table is `depth` deep along the
#   facing direction and `width` wide across it, its yaw is the pose's theta.
#   Table heights are the RoboCup@Work service-area heights 0, 0.05, 0.10, 0.15 m.
# - Walls are boxes (centre x, y, size_x, size_y, yaw). The enclosure and the interior
#   walls are NOT published; they were chosen so the west (S3..S7) / east (START, S1, S2)
#   split and the detours of the published path lengths come out roughly right: a
#   divider from the south wall up to y = -11.65 at x = 0.5 and a pillar north-east of it.
#   EXIT stands in front of a 1 m doorway in the north wall.
# - D1, D2, T1..T4, C1 (conveyor), PP1 (precision platform) are this project's
#   additions, laid out around the published places so that every example task
#   string can run on the default arena.
# - Every table is an obstacle for navigation (also the height-0 areas: the robot
#   does not drive over a service area).
name: "2015"
resolution: 0.02        # metres per occupancy cell (as the 2016 map)
bounds: {x_min: -2.70, y_min: -14.40, x_max: 4.70, y_max: -8.70}
robot:
  length: 0.58          # youBot base footprint (youbot.md)
  width: 0.38
  inflate: 0.20         # navigation inflation: half the base width plus 1 cm
table_defaults: {standoff: 0.35, depth: 0.40, width: 0.70}

places:
  START: {x: 3.925776, y: -11.890519, theta: 3.077088}
  S1:    {x: 2.510854, y: -13.377813, theta: -0.005268, table: {height: 0.10}}
  S2:    {x: 2.544332, y: -10.275800, theta: -0.083287, table: {height: 0.05}}
  S3:    {x: -1.684375, y: -13.444420, theta: 3.071386, table: {height: 0.15}}
  S4:    {x: -1.684657, y: -12.554193, theta: 3.140368, table: {height: 0.10}}
  S5:    {x: -1.706570, y: -11.809244, theta: 3.122768, table: {height: 0.00}}
  S6:    {x: -1.712864, y: -10.988499, theta: 3.120443, table: {height: 0.05}}
  S7:    {x: -1.744885, y: -10.208173, theta: -3.127836, table: {height: 0.15}}
  EXIT:  {x: 0.532509, y: -9.344218, theta: 1.533976}
  # --- project additions ---
  D1:    {x: 1.50, y: -13.45, theta: -1.570796, table: {height: 0.00}}   # south wall, east of the divider
  D2:    {x: 3.75, y: -12.90, theta: 0.0, table: {height: 0.05}}        # east wall, south of START
  T1:    {x: -1.00, y: -9.65, theta: 1.570796, table: {height: 0.10}}   # north wall, west of the doorway
  T2:    {x: 1.70, y: -9.65, theta: 1.570796, table: {height: 0.15}}    # north wall, east of the doorway
  T3:    {x: 3.90, y: -9.65, theta: 1.570796, table: {height: 0.05}}    # north-east corner
  T4:    {x: -0.50, y: -13.45, theta: -1.570796, table: {height: 0.00}} # south wall, west of the divider
  C1:    {x: -0.30, y: -12.70, theta: 0.0, table: {height: 0.10, width: 1.00}}     # conveyor on the divider's west face
  PP1:   {x: 1.30, y: -12.70, theta: 3.141593, table: {height: 0.05, width: 0.60}} # precision platform, divider's east face

walls:
  - {name: west,          x: -2.56, y: -11.55, size_x: 0.10, size_y: 5.80}
  - {name: east,          x: 4.55,  y: -11.55, size_x: 0.10, size_y: 5.80}
  - {name: south,         x: 1.00,  y: -14.25, size_x: 7.32, size_y: 0.10}
  - {name: north-west,    x: -1.28, y: -8.85,  size_x: 2.66, size_y: 0.10}  # to the doorway at x 0.05
  - {name: north-east,    x: 2.825, y: -8.85,  size_x: 3.55, size_y: 0.10}  # from the doorway at x 1.05
  - {name: divider,       x: 0.50,  y: -12.925, size_x: 0.10, size_y: 2.55}
  - {name: pillar,        x: 1.60,  y: -11.90, size_x: 0.30, size_y: 0.30}
