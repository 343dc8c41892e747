name: bad_param
resources: {lift: {combine: sum}}
robots:
  - {id: r1, resources: {lift: 3}}
tasks:
  - {id: t1, value: 10, requires: {lift: 2}}
allocation:
  method: optimal
  params: {node_limit: -3}
