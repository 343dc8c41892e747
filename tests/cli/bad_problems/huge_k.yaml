# Accepted by the loader; a run then failed in its first allocation round.
name: huge_k
resources: {lift: {combine: sum}}
robots:
  - {id: r1, resources: {lift: 3}}
tasks:
  - {id: t1, value: 10, requires: {lift: 2}}
allocation:
  method: iq-asymtre
  params: {k: 2147483648}
