// Loads allocation problem files (and the allocation part of scenario files)
// into allocation::Problem: the YAML side of allocation/problem_file.h, which
// reads the keys (three forms, allocation/README.md). This part parses the
// file once, hands it over as an allocation::Tree, and puts file:line:col on
// what the reader rejects.
#ifndef COALESCE_BEHAVIORS_LIVE_PROBLEM_LOADER_H_
#define COALESCE_BEHAVIORS_LIVE_PROBLEM_LOADER_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "allocation/explicit_form.h"
#include "allocation/model.h"
#include "allocation/tree.h"
#include "sim/yaml_file.h"

namespace coalesce::live {

// The strict YAML reader lives in sim/ (sim/yaml_file.h); the run library
// names its types as it always has.
using sim::Document;
using sim::JoinPath;
using sim::LoadError;
using sim::Mark;
using sim::Node;

// One pass criterion on an allocation (the file's `expect:` list).
struct AllocationExpectation {
  std::string method;          // empty: the file's allocation.method
  allocation::Tree params;     // null: the file's allocation.params
  allocation::Tree check;      // the entry itself: task, robots, leader, score, unassigned, stats, ...
  Mark mark;
};

struct ProblemFile {
  std::string path;
  std::shared_ptr<const Document> doc;   // kept so later errors still get file:line:col
  std::shared_ptr<const Document> world_doc;  // the scenario's world file, when the team comes from it
  bool is_explicit = false;
  allocation::Problem problem;     // device or plain form
  allocation::ExplicitProblem explicit_problem;  // explicit form
  std::string method;              // allocation.method ("" when absent)
  allocation::Tree params;         // allocation.params (null when absent)
  std::vector<AllocationExpectation> expectations;
};

// Reads a problem or scenario file. Bad input throws LoadError with
// file:line:col: key.path: expected X, got Y.
ProblemFile LoadProblemFile(const std::string& path);
// The same from text (tests).
ProblemFile ParseProblemText(const std::string& text, const std::string& file);
// The same from a document already parsed (a scenario's), so a file is read
// once; `world_doc` is the scenario's world file when it names one (else
// it is loaded when the team comes from it).
ProblemFile ReadProblemDocument(std::shared_ptr<const Document> doc,
                                std::shared_ptr<const Document> world_doc = nullptr);

// The method of a file whose allocation: names none.
inline const std::string kDefaultMethod = "optimal";

}  // namespace coalesce::live

#endif  // COALESCE_BEHAVIORS_LIVE_PROBLEM_LOADER_H_
