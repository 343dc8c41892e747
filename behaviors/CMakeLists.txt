# coalesce::behaviors: controllers that turn sensor readings into wheel
# commands; sees sim's sensor interfaces only, never an engine header.
add_library(coalesce_behaviors STATIC
  wander.cc
  task_registry.cc
  task_judges.cc
  task_roles.cc
  controller_registry.cc
  task_manager.cc
  task_repair.cc
  fault_monitor.cc
  task_motion.cc
  box_push.cc
  forage.cc
  sentry.cc
  local_planner.cc
  grid_planner.cc
  reach.cc
  navigate.cc
  localization_filter.cc
  find_entity.cc
  live_visibility.cc
  comm_channel.cc
  task_manager_plan.cc
  task_jams.cc
  jam_monitor.cc
)
# Eigen: the localization filter's fixed-size matrices (its header is public).
target_link_libraries(coalesce_behaviors PUBLIC coalesce_sim coalesce_allocation Eigen3::Eigen)
add_library(coalesce::behaviors ALIAS coalesce_behaviors)
add_subdirectory(live)
