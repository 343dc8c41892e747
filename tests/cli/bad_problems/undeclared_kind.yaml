name: undeclared_kind
resource_space:
  bumper: {rarity: 1, attributes: {push: {max: 20, combine: sum}}}
robots:
  - {id: r1, devices: [{kind: bumper, push: 12}, {kind: sonar, range: 3}]}
tasks:
  - id: look
    value: 10
    needs: [{kind: sonar}]
allocation: {method: optimal}
