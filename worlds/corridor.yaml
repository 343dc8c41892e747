# A corridor 1.2 m wide and 2 m long through a wall across a 10 m x 6 m
# walled arena: the only way between the west and the east half. Two robots
# of 0.4 m cannot pass each other in it while keeping the local planner's
# clearance (0.35 m from the centre to anything), so two teams crossing in
# opposite directions meet head on unless one gives way. Keys and units:
# worlds/README.md.
name: corridor
arena: {width: 10, height: 6, walls: true, wall_thickness: 0.1}
obstacles:
  - {id: wall_south, shape: box, size: [2.0, 2.4], pose: [5.0, 1.2, 0]}
  - {id: wall_north, shape: box, size: [2.0, 2.4], pose: [5.0, 4.8, 0]}
