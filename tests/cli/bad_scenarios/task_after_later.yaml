# A task's precondition (after:) names a task listed after it: the order
# could have a cycle, so only earlier tasks may be named.
world: {arena: {width: 8, height: 6}}
robot_types: {rover: {body: {shape: circle, radius: 0.2}, devices: [{kind: gps}, {kind: fiducial}]}}
robots: [{id: r1, type: rover, pose: [2, 2.5]}, {id: r2, type: rover, pose: [2, 3.5]}, {id: m, type: rover, pose: [6, 3], fiducial: 50}]
tasks:
  - {id: go, type: navigate, value: 10, goal: [6, 2], after: [find]}
  - {id: find, type: find_entity, value: 10, target: m, numbers: {target_fiducial: 50}}
