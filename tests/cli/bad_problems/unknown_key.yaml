name: unknown_key
resources: {lift: {combine: sum}}
robots:
  - {id: r1, resources: {lift: 3}, speed: 2}
tasks:
  - {id: t1, value: 10, requires: {lift: 2}}
allocation: {method: optimal}
