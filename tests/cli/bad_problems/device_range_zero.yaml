name: device_range_zero
resource_space:
  comm: {rarity: 1}
robots:
  - {id: r1, devices: [{kind: comm, range: 0}]}
tasks:
  - {id: t1, value: 10, needs: [{kind: comm}]}
allocation: {method: optimal}
