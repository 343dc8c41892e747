name: duplicate_robot
resources: {lift: {combine: sum}}
robots:
  - {id: r1, resources: {lift: 3}}
  - {id: r1, resources: {lift: 4}}
allocation: {method: optimal}
