# `coalesce allocate` ended in std::terminate (an uncaught InputError).
name: nan_cost_unused
resources: {lift: {combine: sum}}
robots:
  - {id: r1, resources: {lift: 3}}
tasks:
  - {id: t1, value: 10, requires: {lift: 2}}
allocation:
  method: vig-adams
  params: {cost_unused: .nan}
