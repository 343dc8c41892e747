name: unknown_slot
resource_space:
  bumper: {rarity: 1, attributes: {push: {max: 20, combine: sum}}}
  laser: {rarity: 2, attributes: {range: {max: 8, combine: max}}}
robots:
  - {id: r1, devices: [{kind: bumper, push: 12}]}
tasks:
  - id: push
    value: 10
    needs:
      - {slot: a, kind: bumper}
      - {slot: b, kind: laser}
    constraints: [{different: [a, c]}]
allocation: {method: optimal}
