// Reads the allocation keys of a problem file or a scenario file into
// Problem / ExplicitProblem. Three forms, documented in allocation/README.md:
// the device form (resource_space + robot_types/robots with devices), the
// plain numeric form (resources + robots with resources), and the explicit
// form of the coalition-formation literature (n_agents, n_tasks, values).
//
// The input is the file as a Tree (tree.h) that keeps what the file wrote;
// the caller parses the file (YAML for `coalesce`) and turns an InputError
// back into file:line:col through the nodes' source() ids, or through the
// error's path when it has none.
#ifndef COALESCE_ALLOCATION_PROBLEM_FILE_H_
#define COALESCE_ALLOCATION_PROBLEM_FILE_H_

#include <functional>
#include <string>
#include <vector>

#include "allocation/explicit_form.h"
#include "allocation/model.h"
#include "allocation/tree.h"

namespace coalesce::allocation {

// One pass criterion on an allocation (an entry of the file's `expect:`).
struct FileExpectation {
  std::string method;  // empty: the file's allocation.method
  Tree params;         // null: the file's allocation.params
  Tree check;          // the entry itself: task, robots, leader, score, unassigned, stats, ...
  int source = -1;     // the entry's Tree::source(), for the position of a later failure
};

struct ProblemFile {
  bool is_explicit = false;
  Problem problem;                   // device or plain form
  ExplicitProblem explicit_problem;  // explicit form
  std::string method;                // allocation.method ("" when absent; "optimal" when explicit)
  Tree params;                       // allocation.params (null when absent)
  std::vector<FileExpectation> expectations;
};

// A scenario's `world:` names a world file whose robot_types and robots make
// the team (device form only). Given the value as written, returns the world
// file's tree, or nullptr when there is none to read (the scenario reader
// reports a bad name). Parsing the file is the caller's: allocation reads
// no files.
using WorldTree = std::function<const Tree*(const std::string& world)>;

// Bad input throws InputError (path, expected, got), with At(source, at_key)
// set wherever the reader holds the node.
ProblemFile ReadProblemFile(const Tree& root, const WorldTree& world = nullptr);

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_PROBLEM_FILE_H_
