name: malformed
resources:
  lift: {combine: sum
robots: []
