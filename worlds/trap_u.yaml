# A U-shaped trap between the start and the goal: a 9 m x 6 m walled arena
# with a U of three walls open toward the west, 2.6 m wide inside and 1.7 m
# deep. A robot at the west end driving straight at a goal at the east end
# runs into the U; a purely local planner sees walls ahead and on both sides
# there and turns back and forth inside it (a local minimum). Around either
# arm is a 1.4 m wide way. Keys and units: worlds/README.md.
name: trap_u
arena: {width: 9, height: 6, walls: true, wall_thickness: 0.1}
obstacles:
  - {id: u_bottom, shape: box, size: [0.2, 3.0], pose: [5.0, 3.0, 0]}
  - {id: u_south, shape: box, size: [1.8, 0.2], pose: [4.2, 1.6, 0]}
  - {id: u_north, shape: box, size: [1.8, 0.2], pose: [4.2, 4.4, 0]}
