# A task parameter naming a robot the team lacks: accepted by the loader, a
# run then failed in its first allocation round.
name: unknown_task_robot
resources: {lift: {combine: sum}}
robots:
  - {id: r1, resources: {lift: 3}}
tasks:
  - {id: t1, value: 10, requires: {lift: 2}, params: {robot: r9}}
allocation:
  method: iq-asymtre
