// Placeholder: the allocation-core work fills these in.
#include "allocation/model.h"

namespace coalesce::allocation {

int ResourceSpace::KindIndex(const std::string& kind) const {
  for (int i = 0; i < static_cast<int>(kinds.size()); ++i) {
    if (kinds[i].name == kind) return i;
  }
  return -1;
}
int ResourceSpace::DimensionIndex(const std::string& name) const {
  for (int i = 0; i < static_cast<int>(dimensions.size()); ++i) {
    if (dimensions[i].name == name) return i;
  }
  return -1;
}
int Problem::RobotIndex(const std::string& id) const {
  for (int i = 0; i < static_cast<int>(robots.size()); ++i) {
    if (robots[i].id == id) return i;
  }
  return -1;
}
int Problem::TaskIndex(const std::string& id) const {
  for (int i = 0; i < static_cast<int>(tasks.size()); ++i) {
    if (tasks[i].id == id) return i;
  }
  return -1;
}
void FinishResourceSpace(ResourceSpace&) {}
void DeriveRobotResources(const ResourceSpace&, Robot&) {}
double TotalValue(const Problem& problem, const Result& result) {
  double total = 0;
  for (const Assignment& a : result.assignments) total += problem.tasks[a.task].value;
  return total;
}
void ValidateProblem(const Problem&) {}

}  // namespace coalesce::allocation
