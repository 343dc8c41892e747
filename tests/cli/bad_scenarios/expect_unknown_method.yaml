# A run criterion for one method names a method nobody registered.
world: {arena: {width: 8, height: 6}}
robot_types: {rover: {body: {shape: circle, radius: 0.2}, devices: [{kind: gps}]}}
robots: [{id: r1, type: rover, pose: [2, 2.5]}]
tasks:
  - {id: go, type: navigate, value: 10, goal: [6, 2]}
expect:
  - {task: go, outcome: succeeded, method: vig-adam}
