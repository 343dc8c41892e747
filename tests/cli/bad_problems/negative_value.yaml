name: negative_value
resources: {lift: {combine: sum}}
robots:
  - {id: r1, resources: {lift: 3}}
tasks:
  - {id: t1, value: 10}
  - {id: t2, value: -5}
allocation: {method: optimal}
