name: negative_capacity
resources: {lift: {combine: sum}, range: {combine: max, max: 10}}
robots:
  - {id: r1, resources: {lift: 3, range: 8}}
  - {id: r2, resources: {lift: -1, range: 2}}
tasks:
  - {id: t1, value: 10, requires: {lift: 2}}
allocation: {method: optimal}
