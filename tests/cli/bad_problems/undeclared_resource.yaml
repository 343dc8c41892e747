name: undeclared_resource
resources:
  lift: {combine: sum}
robots:
  - {id: r1, resources: {lift: 3}}
tasks:
  - id: t1
    value: 10
    requires: {lift: 2, range: 4}
allocation: {method: optimal}
