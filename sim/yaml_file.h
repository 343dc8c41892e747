// Strict YAML reading with positions: every value knows its file, line,
// column and key path, so every complaint about input reads
//   file:line:col: key.path: expected X, got Y
// Unknown keys are errors; numbers must be finite; types are never guessed.
#ifndef COALESCE_SIM_YAML_FILE_H_
#define COALESCE_SIM_YAML_FILE_H_

#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "allocation/tree.h"

namespace coalesce::sim {

struct Mark {
  std::string file;
  int line = 0;  // 1-based; 0 when unknown
  int col = 0;   // 1-based
};

// Bad input. what() is the full "file:line:col: path: expected X, got Y" line.
class LoadError : public std::runtime_error {
 public:
  LoadError(const Mark& mark, const std::string& path, const std::string& expected,
            const std::string& got);
  const Mark& mark() const { return mark_; }
  const std::string& path() const { return path_; }
  const std::string& expected() const { return expected_; }
  const std::string& got() const { return got_; }

 private:
  Mark mark_;
  std::string path_, expected_, got_;
};

class Document;

// Positions of the nodes of a tree built by Node::ToFileTree, indexed by
// allocation::Tree::source(): where each node is written (Node::mark()) and
// where the key of its map entry is (the node's own mark when it has none).
struct TreeMarks {
  std::vector<Mark> value;
  std::vector<Mark> key;
};

// The parser's node, kept out of the headers (the parser is private to sim).
struct YamlNode;

// A value in a loaded document, with its key path ("robots[2].pose").
class Node {
 public:

  const std::string& path() const { return path_; }
  Mark mark() const;
  bool IsMap() const;
  bool IsList() const;
  bool IsScalar() const;
  bool IsNull() const;
  size_t Size() const;                 // items of a list, entries of a map, else 0
  const std::string& Scalar() const;   // a scalar's text as written; empty for others

  // Map access. Find: nullopt when absent; Get: LoadError when absent.
  std::optional<Node> Find(const std::string& key) const;
  Node Get(const std::string& key) const;
  // Unknown keys are errors, reported at the key.
  void CheckKeys(const std::vector<std::string>& allowed) const;
  std::vector<std::pair<std::string, Node>> Entries() const;  // in file order
  std::vector<Node> Items() const;                            // a list

  double Number() const;                  // finite
  double PositiveNumber() const;          // finite and > 0
  double NonNegativeNumber() const;       // finite and >= 0
  double NumberIn(double lo, double hi) const;
  long long Int(long long lo, long long hi) const;
  bool Bool() const;
  std::string String() const;             // a scalar that is not a number or bool
  std::string OneOf(const std::vector<std::string>& choices) const;
  // A list of exactly `n` finite numbers (n = 0: any length).
  std::vector<double> Numbers(size_t n) const;
  std::vector<std::string> Strings() const;

  // Converts this subtree into an allocation::Tree carrying the same paths.
  // Duplicate and complex keys are LoadErrors here (a section handed whole
  // to a method).
  allocation::Tree ToTree() const;
  // The subtree as a Tree that keeps what the file wrote, for a loader that
  // reads a whole file through allocation::Tree (allocation/tree.h): scalar
  // text, every entry with duplicate and complex keys, each node's source()
  // an index into `marks`. Appends to `marks`, so one table serves a scenario
  // and its world file. Never throws on content: the reader judges it.
  allocation::Tree ToFileTree(TreeMarks& marks) const;

  // "the string \"x\"", "the number 3", "a list of 2", "a map", "nothing".
  std::string Describe() const;
  [[noreturn]] void Fail(const std::string& expected) const;
  [[noreturn]] void Fail(const std::string& expected, const std::string& got) const;

 private:
  friend class Document;
  Node(std::shared_ptr<const YamlNode> node, std::string path, const Document* doc);
  allocation::Tree FileTree(TreeMarks& marks, const Mark& key) const;

  std::shared_ptr<const YamlNode> node_;
  std::string path_;
  const Document* doc_;
};

// A loaded YAML file. Keeps a table of every key path's position so errors
// raised later by code that only knows a path (allocation::InputError,
// sim::DefIssue) still point at a line and column.
class Document {
 public:
  // Reads and parses `file`; a missing file or a syntax error is a LoadError.
  static std::unique_ptr<Document> Load(const std::string& file);
  // Parses text as if it came from `file` (tests).
  static std::unique_ptr<Document> Parse(const std::string& text, const std::string& file);

  Node Root() const;
  const std::string& file() const { return file_; }
  // The mark of `path`, or of its longest known prefix, or line 0.
  Mark MarkOf(const std::string& path) const;
  // The mark of the key that ends `path` ("tasks[0].bogus": where "bogus"
  // is written), or MarkOf(path) when `path` does not end in a key.
  Mark KeyMarkOf(const std::string& path) const;
  // Turns an error known only by path into a LoadError with position.
  LoadError ErrorAt(const std::string& path, const std::string& expected,
                    const std::string& got) const;

 private:
  Document() = default;

  std::string file_;
  std::shared_ptr<const YamlNode> root_;
  std::map<std::string, Mark> marks_;
  std::map<std::string, Mark> key_marks_;
};

// Joins key paths: Join("robots[2]", "pose") == "robots[2].pose".
std::string JoinPath(const std::string& parent, const std::string& key);

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_YAML_FILE_H_
