#include "sim/yaml_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "allocation/tree_reader.h"

namespace coalesce::sim {

struct YamlNode {
  YAML::Node node;
};

namespace {

std::shared_ptr<const YamlNode> Wrap(YAML::Node node) {
  return std::make_shared<const YamlNode>(YamlNode{std::move(node)});
}

// Aliases let a few hundred bytes describe billions of nodes (anchors nested
// a few levels deep, each listing the previous one several times). The
// committed files have at most about 1,200 nodes; a hundred thousand leaves
// room for large generated teams and bounds the work of walking a document.
constexpr size_t kMaxNodes = 100000;

// An echoed value (a key in the path, a string in what was got) can be as
// long as the file; a message stays one readable line. What is expected is
// our own text and stays whole (a list of the allowed keys). The cutting is
// allocation::read's, so a message reads the same whoever parsed the file.
using allocation::read::DescribeString;
using allocation::read::FormatNumber;
using allocation::read::Shorten;

std::string FormatError(const Mark& mark, const std::string& path, const std::string& expected,
                        const std::string& got) {
  std::ostringstream os;
  os << mark.file << ":" << mark.line << ":" << mark.col << ": "
     << (path.empty() ? "(top)" : Shorten(path)) << ": expected " << expected << ", got "
     << Shorten(got);
  return os.str();
}

Mark ToMark(const std::string& file, const YAML::Mark& m) {
  // yaml-cpp counts from 0 and uses -1 for "unknown".
  return Mark{file, m.line < 0 ? 0 : m.line + 1, m.column < 0 ? 0 : m.column + 1};
}

// Parses a scalar as a number only when it reads as one in full, so "3m" and
// "true" are not numbers.
std::optional<double> ScalarNumber(const YAML::Node& n) {
  if (!n.IsScalar() || n.Tag() == "!") return std::nullopt;  // quoted: a string
  const std::string& s = n.Scalar();
  if (s.empty()) return std::nullopt;
  if (s == ".inf" || s == "+.inf" || s == ".Inf") return INFINITY;
  if (s == "-.inf" || s == "-.Inf") return -INFINITY;
  if (s == ".nan" || s == ".NaN" || s == "nan") return NAN;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0') return std::nullopt;
  // strtod takes "inf" and "nan" spelled out and hex floats; YAML does not.
  for (char c : s) {
    if (std::isalpha(static_cast<unsigned char>(c)) && c != 'e' && c != 'E') return std::nullopt;
  }
  return v;
}

std::optional<bool> ScalarBool(const YAML::Node& n) {
  if (!n.IsScalar() || n.Tag() == "!") return std::nullopt;
  const std::string& s = n.Scalar();
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  return std::nullopt;
}

}  // namespace

LoadError::LoadError(const Mark& mark, const std::string& path, const std::string& expected,
                     const std::string& got)
    : std::runtime_error(FormatError(mark, path, expected, got)),
      mark_(mark), path_(path), expected_(expected), got_(got) {}

std::string JoinPath(const std::string& parent, const std::string& key) {
  return allocation::read::JoinPath(parent, key);
}

Node::Node(std::shared_ptr<const YamlNode> node, std::string path, const Document* doc)
    : node_(std::move(node)), path_(std::move(path)), doc_(doc) {}

bool Node::IsMap() const { return node_->node.IsMap(); }
bool Node::IsList() const { return node_->node.IsSequence(); }
bool Node::IsScalar() const { return node_->node.IsScalar(); }
bool Node::IsNull() const { return !node_->node.IsDefined() || node_->node.IsNull(); }
size_t Node::Size() const {
  return node_->node.IsMap() || node_->node.IsSequence() ? node_->node.size() : 0;
}
const std::string& Node::Scalar() const { return node_->node.Scalar(); }

Mark Node::mark() const {
  if (node_->node.IsDefined()) {
    Mark m = ToMark(doc_->file(), node_->node.Mark());
    if (m.line > 0) return m;
  }
  return doc_->MarkOf(path_);
}

std::string Node::Describe() const {
  if (IsNull()) return "nothing";
  if (node_->node.IsMap()) return "a map";
  if (node_->node.IsSequence()) return "a list of " + std::to_string(node_->node.size());
  if (auto b = ScalarBool(node_->node)) return *b ? "true" : "false";
  if (auto v = ScalarNumber(node_->node)) return "the number " + FormatNumber(*v);
  return DescribeString(node_->node.Scalar());
}

void Node::Fail(const std::string& expected) const { Fail(expected, Describe()); }
void Node::Fail(const std::string& expected, const std::string& got) const {
  throw LoadError(mark(), path_, expected, got);
}

std::optional<Node> Node::Find(const std::string& key) const {
  if (IsNull()) return std::nullopt;
  if (!node_->node.IsMap()) Fail("a map");
  for (auto it = node_->node.begin(); it != node_->node.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) {
      return Node(Wrap(it->second), JoinPath(path_, key), doc_);
    }
  }
  return std::nullopt;
}

Node Node::Get(const std::string& key) const {
  if (auto n = Find(key)) return *n;
  throw LoadError(mark(), JoinPath(path_, key), "a value (required key)", "nothing");
}

void Node::CheckKeys(const std::vector<std::string>& allowed) const {
  if (IsNull()) return;
  if (!node_->node.IsMap()) Fail("a map");
  for (auto it = node_->node.begin(); it != node_->node.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : "?";
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw LoadError(ToMark(doc_->file(), it->first.Mark()), JoinPath(path_, key),
                      "one of the keys {" + list + "}", "unknown key '" + key + "'");
    }
  }
}

std::vector<std::pair<std::string, Node>> Node::Entries() const {
  std::vector<std::pair<std::string, Node>> out;
  if (IsNull()) return out;
  if (!node_->node.IsMap()) Fail("a map");
  std::set<std::string> seen;  // a map of many keys stays linear
  for (auto it = node_->node.begin(); it != node_->node.end(); ++it) {
    if (!it->first.IsScalar()) {
      throw LoadError(ToMark(doc_->file(), it->first.Mark()), path_, "a plain key", "a complex key");
    }
    const std::string key = it->first.Scalar();
    if (!seen.insert(key).second) {
      throw LoadError(ToMark(doc_->file(), it->first.Mark()), JoinPath(path_, key),
                      "a key given once", "a duplicate key");
    }
    out.emplace_back(key, Node(Wrap(it->second), JoinPath(path_, key), doc_));
  }
  return out;
}

std::vector<Node> Node::Items() const {
  std::vector<Node> out;
  if (!node_->node.IsSequence()) Fail("a list");
  for (size_t i = 0; i < node_->node.size(); ++i) {
    out.push_back(Node(Wrap(node_->node[i]), path_ + "[" + std::to_string(i) + "]", doc_));
  }
  return out;
}

double Node::Number() const {
  auto v = ScalarNumber(node_->node);
  if (!v) Fail("a number");
  if (!std::isfinite(*v)) Fail("a finite number");
  return *v;
}
double Node::PositiveNumber() const {
  const double v = Number();
  if (!(v > 0)) Fail("a positive number");
  return v;
}
double Node::NonNegativeNumber() const {
  const double v = Number();
  if (v < 0) Fail("a number >= 0");
  return v;
}
double Node::NumberIn(double lo, double hi) const {
  const double v = Number();
  if (v < lo || v > hi) Fail("a number in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]");
  return v;
}
long long Node::Int(long long lo, long long hi) const {
  auto v = ScalarNumber(node_->node);
  const std::string want = "a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!v || !std::isfinite(*v) || *v != std::floor(*v) || *v < static_cast<double>(lo) ||
      *v > static_cast<double>(hi)) {
    Fail(want);
  }
  return static_cast<long long>(*v);
}
bool Node::Bool() const {
  auto b = ScalarBool(node_->node);
  if (!b) Fail("true or false");
  return *b;
}
std::string Node::String() const {
  if (!node_->node.IsScalar() || IsNull()) Fail("a string");
  return node_->node.Scalar();
}
std::string Node::OneOf(const std::vector<std::string>& choices) const {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : "|") + c;
  if (!node_->node.IsScalar()) Fail(list);
  const std::string s = node_->node.Scalar();
  if (std::find(choices.begin(), choices.end(), s) == choices.end()) Fail(list);
  return s;
}
std::vector<double> Node::Numbers(size_t n) const {
  const std::string want = n == 0 ? "a list of numbers" : "a list of " + std::to_string(n) + " numbers";
  if (!node_->node.IsSequence() || (n != 0 && node_->node.size() != n)) Fail(want);
  std::vector<double> out;
  for (const Node& item : Items()) out.push_back(item.Number());
  return out;
}
std::vector<std::string> Node::Strings() const {
  if (!node_->node.IsSequence()) Fail("a list of strings");
  std::vector<std::string> out;
  for (const Node& item : Items()) out.push_back(item.String());
  return out;
}

allocation::Tree Node::ToTree() const {
  using allocation::Tree;
  if (IsNull()) return Tree::Null(path_);
  if (node_->node.IsMap()) {
    Tree t = Tree::Map(path_);
    for (const auto& [k, v] : Entries()) t.Set(k, v.ToTree());
    return t;
  }
  if (node_->node.IsSequence()) {
    Tree t = Tree::List(path_);
    for (const Node& item : Items()) t.Add(item.ToTree());
    return t;
  }
  if (auto b = ScalarBool(node_->node)) return Tree::Bool(*b, path_);
  if (auto v = ScalarNumber(node_->node)) return Tree::Number(*v, path_);
  return Tree::String(node_->node.Scalar(), path_);
}

allocation::Tree Node::ToFileTree(TreeMarks& marks) const { return FileTree(marks, mark()); }

allocation::Tree Node::FileTree(TreeMarks& marks, const Mark& key) const {
  using allocation::Tree;
  const YAML::Node& n = node_->node;
  Tree t;
  if (IsNull()) {
    t = Tree::Null(path_);
  } else if (n.IsMap()) {
    t = Tree::Map(path_);
    for (auto it = n.begin(); it != n.end(); ++it) {
      const bool plain = it->first.IsScalar();
      const std::string k = plain ? it->first.Scalar() : "?";
      const Node child(Wrap(it->second), JoinPath(path_, k), doc_);
      t.Append(k, child.FileTree(marks, ToMark(doc_->file(), it->first.Mark())))
          .set_complex_key(!plain);
    }
  } else if (n.IsSequence()) {
    t = Tree::List(path_);
    for (const Node& item : Items()) t.Add(item.FileTree(marks, item.mark()));
  } else if (auto b = ScalarBool(n)) {
    t = Tree::Bool(*b, path_).set_text(n.Scalar());
  } else if (auto v = ScalarNumber(n)) {
    t = Tree::Number(*v, path_).set_text(n.Scalar());
  } else {
    t = Tree::String(n.Scalar(), path_);
  }
  marks.value.push_back(mark());
  marks.key.push_back(key);
  t.set_source(static_cast<int>(marks.value.size()) - 1);
  return t;
}

namespace {
// Records the mark of every key path below `node`.
void IndexMarks(const YAML::Node& node, const std::string& path, const std::string& file,
                std::map<std::string, Mark>& marks, std::map<std::string, Mark>& key_marks) {
  if (!node.IsDefined()) return;
  marks[path] = ToMark(file, node.Mark());
  if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) continue;
      const std::string key_path = JoinPath(path, it->first.Scalar());
      key_marks.emplace(key_path, ToMark(file, it->first.Mark()));
      IndexMarks(it->second, key_path, file, marks, key_marks);
    }
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) {
      IndexMarks(node[i], path + "[" + std::to_string(i) + "]", file, marks, key_marks);
    }
  }
}
}  // namespace

std::unique_ptr<Document> Document::Load(const std::string& file) {
  // A device or a pipe (a `world: /dev/zero`) would be read without end.
  std::error_code ec;
  if (std::filesystem::exists(file, ec) && !std::filesystem::is_regular_file(file, ec)) {
    throw LoadError(Mark{file, 0, 0}, "", "a readable YAML file", "not a regular file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw LoadError(Mark{file, 0, 0}, "", "a readable YAML file", "no such file");
  std::stringstream ss;
  ss << in.rdbuf();
  return Parse(ss.str(), file);
}

std::unique_ptr<Document> Document::Parse(const std::string& text, const std::string& file) {
  std::unique_ptr<Document> doc(new Document());
  doc->file_ = file;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    Mark mark = ToMark(file, e.mark);
    if (mark.line == 0) {
      // yaml-cpp gives no position for some errors at the end of the input
      // (a file cut short inside a map); the end is where it went wrong.
      mark.line = 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n'));
      const size_t last = text.rfind('\n');
      mark.col = 1 + static_cast<int>(last == std::string::npos ? text.size() : text.size() - last - 1);
    }
    throw LoadError(mark, "", "well-formed YAML", e.msg);
  }
  // Count the nodes with aliases expanded, without recursion, before
  // anything walks the tree. Each top-level entry is counted in full before
  // the next, so the one that goes past the bound is the one reported.
  struct Pending {
    YAML::Node node;
    int top;  // index into `tops`: the top-level entry the node lies in
  };
  std::vector<std::pair<std::string, YAML::Node>> tops;  // (key path, value)
  if (root.IsMap()) {
    for (auto it = root.begin(); it != root.end(); ++it) {
      tops.emplace_back(it->first.IsScalar() ? it->first.Scalar() : "", it->second);
    }
  } else if (root.IsSequence()) {
    for (size_t i = 0; i < root.size(); ++i) {
      tops.emplace_back("[" + std::to_string(i) + "]", root[i]);
    }
  }
  size_t nodes = 1;  // the root
  for (int t = 0; t < static_cast<int>(tops.size()); ++t) {
    std::vector<Pending> stack = {{tops[t].second, t}};
    while (!stack.empty()) {
      const YAML::Node n = stack.back().node;
      stack.pop_back();
      if (!n.IsDefined()) continue;
      if (++nodes > kMaxNodes) {
        throw LoadError(ToMark(file, tops[t].second.Mark()), tops[t].first,
                        "a document of at most " + std::to_string(kMaxNodes) +
                            " nodes with aliases expanded",
                        "more (aliases nested too deep)");
      }
      if (n.IsMap()) {
        for (auto it = n.begin(); it != n.end(); ++it) stack.push_back({it->second, t});
      } else if (n.IsSequence()) {
        for (auto it = n.begin(); it != n.end(); ++it) stack.push_back({*it, t});
      }
    }
  }
  IndexMarks(root, "", file, doc->marks_, doc->key_marks_);
  doc->root_ = Wrap(root);
  if (doc->marks_[""].line == 0) {
    // An empty document (nothing, or only comments) is wrong as a whole.
    doc->marks_[""] = Mark{file, 1, 1};
  }
  return doc;
}

Node Document::Root() const { return Node(root_, "", this); }

Mark Document::MarkOf(const std::string& path) const {
  std::string p = path;
  while (true) {
    auto it = marks_.find(p);
    if (it != marks_.end() && it->second.line > 0) return it->second;
    if (p.empty()) return Mark{file_, 0, 0};
    const size_t cut = p.find_last_of(".[");
    p = cut == std::string::npos ? "" : p.substr(0, cut);
  }
}

Mark Document::KeyMarkOf(const std::string& path) const {
  auto it = key_marks_.find(path);
  if (it != key_marks_.end() && it->second.line > 0) return it->second;
  return MarkOf(path);
}

LoadError Document::ErrorAt(const std::string& path, const std::string& expected,
                            const std::string& got) const {
  return LoadError(MarkOf(path), path, expected, got);
}

}  // namespace coalesce::sim
