world: {arena: {width: 6, height: 6}}
robot_types: {bot: {body: {shape: circle, radius: 0.2, mass: 5}, devices: [{kind: teleporter}]}}
robots: [{id: a, type: bot, pose: [1, 1]}]
