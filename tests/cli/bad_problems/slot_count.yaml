name: slot_count
resource_space:
  bumper: {rarity: 1, attributes: {push: {max: 20, combine: sum}}}
robots:
  - {id: r1, devices: [{kind: bumper, push: 12}]}
tasks:
  - id: push
    value: 10
    needs:
      - {slot: a, kind: bumper, count: 2}
allocation: {method: optimal}
