name: unknown_device_attribute
resource_space:
  laser: {rarity: 1}
robots:
  - {id: r1, devices: [{kind: laser, range: 8, zoom: 3}]}
tasks:
  - {id: t1, value: 10, needs: [{kind: laser}]}
allocation: {method: optimal}
