name: group_depth
resources: {lift: {combine: sum}}
robots:
  - {id: r1, resources: {lift: 3}, group: [m1, m2_1]}
  - {id: r2, resources: {lift: 3}, group: [m1, m2_1]}
  - {id: r3, resources: {lift: 3}, group: [m1]}
tasks:
  - {id: t1, value: 10, requires: {lift: 2}}
allocation: {method: optimal}
