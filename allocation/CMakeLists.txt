# coalesce::allocation: the problem model, the problem file reader (from a
# Tree: no parser) and every coalition method. Pure and deterministic: the
# standard library only, never sim/, yaml-cpp or an engine (nor Eigen, which
# no file here includes: sim/ and behaviors/ link it where they use it).
add_library(coalesce_allocation STATIC
  tree.cc
  tree_reader.cc
  problem_file.cc
  device_attributes.cc
  model.cc
  registry.cc
  leader_follower.cc
  vig_adams.cc
  csp.cc
  hierarchical.cc
  task_views_methods.cc
  iq_asymtre.cc
  iq_schemas.cc
  optimal.cc
  optimal_ilp.cc
  explicit_form.cc
  requirements.cc
  task_views.cc
  visibility.cc
  instances.cc
)
target_link_libraries(coalesce_allocation PUBLIC coalesce_options)
add_library(coalesce::allocation ALIAS coalesce_allocation)
# optimal-ilp's solvers (Debian: coinor-libcbc-dev, libglpk-dev), private to
# the library: no public header includes them.
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc)
find_library(GLPK_LIBRARY glpk REQUIRED)
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
target_include_directories(coalesce_allocation PRIVATE ${GLPK_INCLUDE_DIR})
target_link_libraries(coalesce_allocation PRIVATE PkgConfig::CBC ${GLPK_LIBRARY})
