name: wrong_type
resources: {lift: {combine: sum}}
robots:
  - {id: r1, resources: {lift: 3}}
tasks:
  - id: t1
    value: high
allocation: {method: optimal}
