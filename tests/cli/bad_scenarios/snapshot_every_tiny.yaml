# The run built its list of snapshot instants by adding 1e-300 to 0: forever.
world: {arena: {width: 6, height: 6}}
robot_types: {bot: {}}
robots: [{id: a, type: bot, pose: [1, 1]}]
render: {snapshot_every: 1e-300}
