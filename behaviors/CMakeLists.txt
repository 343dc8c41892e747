# coalesce::behaviors: task controllers and the live allocation loop (issue 4).
# No sources yet.
