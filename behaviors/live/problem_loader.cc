#include "behaviors/live/problem_loader.h"

#include <utility>

#include "allocation/problem_file.h"
#include "behaviors/live/scenario_file.h"

namespace coalesce::live {
namespace {

// The reader's complaint at its place in the file: the node's (or its key's)
// when the reader held the node, else the position of its path in `doc`
// (ValidateProblem and method parameters know paths only).
LoadError ToLoadError(const allocation::InputError& e, const sim::TreeMarks& marks,
                      const Document& doc) {
  const int s = e.source();
  if (s < 0 || s >= static_cast<int>(marks.value.size())) {
    return doc.ErrorAt(e.path(), e.expected(), e.got());
  }
  return LoadError(e.at_key() ? marks.key[s] : marks.value[s], e.path(), e.expected(), e.got());
}

void Read(ProblemFile& out) {
  sim::TreeMarks marks;  // the scenario's nodes, then its world file's
  const allocation::Tree root = out.doc->Root().ToFileTree(marks);
  allocation::Tree world;
  const auto world_tree = [&](const std::string& name) -> const allocation::Tree* {
    const std::string file = ResolveInclude(out.path, name);
    if (file.empty()) return nullptr;  // the scenario file reports it with its mark
    if (out.world_doc == nullptr || out.world_doc->file() != file) {
      out.world_doc = Document::Load(file);
    }
    world = out.world_doc->Root().ToFileTree(marks);
    return &world;
  };
  allocation::ProblemFile in;
  try {
    in = allocation::ReadProblemFile(root, world_tree);
  } catch (const allocation::InputError& e) {
    throw ToLoadError(e, marks, *out.doc);
  }
  out.is_explicit = in.is_explicit;
  out.problem = std::move(in.problem);
  out.explicit_problem = std::move(in.explicit_problem);
  out.method = std::move(in.method);
  out.params = std::move(in.params);
  for (auto& e : in.expectations) {
    out.expectations.push_back(
        {std::move(e.method), std::move(e.params), std::move(e.check), marks.value[e.source]});
  }
}

}  // namespace

ProblemFile LoadProblemFile(const std::string& path) {
  ProblemFile out;
  out.path = path;
  out.doc = Document::Load(path);
  Read(out);
  return out;
}

ProblemFile ParseProblemText(const std::string& text, const std::string& file) {
  ProblemFile out;
  out.path = file;
  out.doc = Document::Parse(text, file);
  Read(out);
  return out;
}

ProblemFile ReadProblemDocument(std::shared_ptr<const Document> doc,
                                std::shared_ptr<const Document> world_doc) {
  ProblemFile out;
  out.path = doc->file();
  out.doc = std::move(doc);
  out.world_doc = std::move(world_doc);
  Read(out);
  return out;
}

}  // namespace coalesce::live
