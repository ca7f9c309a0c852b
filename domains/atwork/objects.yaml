# RoboCup@Work object catalogue (2014-2016 object set) for planning and simulation.
#
# size: axis-aligned bounding box (x, y, z) in metres of the object lying in its
#   resting pose on a table; x is the long axis. Profiles and the R20 axis are 100 mm.
# shape: the PyBullet primitive: `box` (half extents = size / 2) or `cylinder`
#   (radius = size[1] / 2, length along `axis`: x for lying rods, z for nuts).
# grasp_width: the object's extent across the closed fingers for the chosen grasp
#   (rods and profiles: top-down, across the narrow horizontal axis y; nuts lying flat:
#   across their thickness z, fingers horizontal, since across the flats is 30 / 46 mm).
# Masses are approximate (aluminium 2.7 g/cm3 profiles with their slots, steel 7.85 g/cm3).
#
# Gripper: the stock youBot jaw opens 23 mm (0.0115 per finger). F20 profiles, the
# R20 axis, the M20 nut and the M20_100 bolt fit it; the 40x40 profiles and the M30
# nut do not, which is why RoboCup@Work teams fitted wider custom fingers. The
# simulated gripper therefore needs `jaw_m` (below) to grasp the whole standard set;
# `stock_jaw_m` is kept for reference and for a stock-gripper experiment.
gripper:
  stock_jaw_m: 0.023
  jaw_m: 0.045

aliases:
  V20: R20          # some referee boxes name the round axis V20

# Tokens `o1`, `o2`, ... in task strings (the reference examples use them) are generic,
# otherwise unnamed object types; they get this shape in the simulation, `o<k>` the k-th
# colour of the palette (perception tells them apart by colour; `o7` looks like `o1`).
generic:
  pattern: "o[0-9]+"
  template: {shape: box, size: [0.060, 0.030, 0.030], mass_kg: 0.05, rgba: [0.2, 0.5, 0.9, 1.0], grasp_width: 0.030}
  palette:
    - [0.20, 0.50, 0.90, 1.0]
    - [0.20, 0.75, 0.25, 1.0]
    - [0.90, 0.80, 0.15, 1.0]
    - [0.80, 0.30, 0.80, 1.0]
    - [0.15, 0.80, 0.80, 1.0]
    - [0.95, 0.50, 0.10, 1.0]

types:
  F20_20_B: {shape: box, size: [0.100, 0.020, 0.020], mass_kg: 0.045, rgba: [0.08, 0.08, 0.08, 1.0], grasp_width: 0.020}
  F20_20_G: {shape: box, size: [0.100, 0.020, 0.020], mass_kg: 0.045, rgba: [0.62, 0.62, 0.64, 1.0], grasp_width: 0.020}
  S40_40_B: {shape: box, size: [0.100, 0.040, 0.040], mass_kg: 0.150, rgba: [0.08, 0.08, 0.08, 1.0], grasp_width: 0.040}
  S40_40_G: {shape: box, size: [0.100, 0.040, 0.040], mass_kg: 0.150, rgba: [0.62, 0.62, 0.64, 1.0], grasp_width: 0.040}
  M20_100:  {shape: cylinder, axis: x, size: [0.100, 0.020, 0.020], mass_kg: 0.280, rgba: [0.45, 0.45, 0.48, 1.0], grasp_width: 0.020}
  M20:      {shape: cylinder, axis: z, size: [0.030, 0.030, 0.016], mass_kg: 0.065, rgba: [0.55, 0.55, 0.58, 1.0], grasp_width: 0.016}
  M30:      {shape: cylinder, axis: z, size: [0.046, 0.046, 0.024], mass_kg: 0.220, rgba: [0.55, 0.55, 0.58, 1.0], grasp_width: 0.024}
  R20:      {shape: cylinder, axis: x, size: [0.100, 0.020, 0.020], mass_kg: 0.080, rgba: [0.80, 0.80, 0.83, 1.0], grasp_width: 0.020}
  # containers and cavity plates: insertion targets, never grasped by the planner
  CONTAINER_B:  {shape: box, size: [0.250, 0.150, 0.070], mass_kg: 0.300, rgba: [0.10, 0.25, 0.80, 1.0], container: true}
  CONTAINER_R:  {shape: box, size: [0.250, 0.150, 0.070], mass_kg: 0.300, rgba: [0.80, 0.10, 0.10, 1.0], container: true}
  CAVITY_PLATE: {shape: box, size: [0.300, 0.200, 0.020], mass_kg: 0.500, rgba: [0.90, 0.90, 0.90, 1.0], container: true, cavity_plate: true}
