name: negative_max_size
resources: {lift: {combine: sum}}
robots:
  - {id: r1, resources: {lift: 3}}
tasks:
  - {id: t1, value: 10, max_size: -2}
allocation: {method: optimal}
