world: {arena: {width: 6, height: 6}}
robot_types: {bot: {body: {shape: circle, radius: 0.2}, devices: [{kind: comm, range: 5}]}}
robots: [{id: a, type: bot, pose: [1, 1]}]
tasks: [{id: go, type: navigate, goal: [4, 4]}]
allocation: {method: optimal, messages: radio}
