# coalesce::allocation: the problem model and every coalition method. Pure and
# deterministic: the standard library and Eigen only, never sim/ or an engine.
add_library(coalesce_allocation STATIC
  tree.cc
  model.cc
  registry.cc
  leader_follower.cc
  vig_adams.cc
  csp.cc
  hierarchical.cc
  iq_asymtre.cc
  iq_schemas.cc
  optimal.cc
  explicit_form.cc
  requirements.cc
  visibility.cc
  instances.cc
)
target_link_libraries(coalesce_allocation PUBLIC coalesce_options Eigen3::Eigen)
add_library(coalesce::allocation ALIAS coalesce_allocation)
