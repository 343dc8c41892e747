name: unknown_expect_task
resources: {lift: {combine: sum}}
robots:
  - {id: r1, resources: {lift: 3}}
tasks:
  - {id: t1, value: 10, requires: {lift: 2}}
allocation: {method: optimal}
expect:
  - {task: t2, robots: [r1]}
