// A small ordered document tree (null, bool, number, string, list, map) for
// method parameters and method-specific problem sections. The loader builds it
// from YAML and records each node's key path; a method that rejects a node
// throws InputError with that path, and the loader turns the path into
// file:line:col. Keeps allocation/ free of any parser dependency.
#ifndef COALESCE_ALLOCATION_TREE_H_
#define COALESCE_ALLOCATION_TREE_H_

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace coalesce::allocation {

// Bad input found by the allocation library: `path` is the key path of the
// offending node ("allocation.params.k", "tasks[2].requires.lift").
class InputError : public std::runtime_error {
 public:
  InputError(std::string path, std::string expected, std::string got)
      : std::runtime_error(path + ": expected " + expected + ", got " + got),
        path_(std::move(path)), expected_(std::move(expected)), got_(std::move(got)) {}
  const std::string& path() const { return path_; }
  const std::string& expected() const { return expected_; }
  const std::string& got() const { return got_; }

 private:
  std::string path_, expected_, got_;
};

class Tree {
 public:
  enum class Kind { kNull, kBool, kNumber, kString, kList, kMap };

  Tree() = default;
  static Tree Null(std::string path = "");
  static Tree Bool(bool v, std::string path = "");
  static Tree Number(double v, std::string path = "");
  static Tree String(std::string v, std::string path = "");
  static Tree List(std::string path = "");
  static Tree Map(std::string path = "");

  Kind kind() const { return kind_; }
  const std::string& path() const { return path_; }
  bool is_null() const { return kind_ == Kind::kNull; }
  bool is_map() const { return kind_ == Kind::kMap; }
  bool is_list() const { return kind_ == Kind::kList; }

  // Typed access; each throws InputError(path, expected, what it is).
  bool AsBool() const;
  double AsNumber() const;
  // A number that is a whole number within [lo, hi].
  long long AsInt(long long lo, long long hi) const;
  const std::string& AsString() const;
  const std::vector<Tree>& AsList() const;
  const std::vector<std::pair<std::string, Tree>>& AsMap() const;

  // Map access: nullptr when absent (or when this is null: an absent section).
  const Tree* Find(const std::string& key) const;
  // Throws InputError when the key is missing.
  const Tree& At(const std::string& key) const;
  double NumberOr(const std::string& key, double fallback) const;
  std::string StringOr(const std::string& key, const std::string& fallback) const;
  bool BoolOr(const std::string& key, bool fallback) const;
  // Throws InputError naming the first key not in `allowed`: unknown keys are
  // errors everywhere.
  void CheckKeys(const std::vector<std::string>& allowed) const;

  // Building.
  Tree& Add(Tree item);                         // list
  Tree& Set(const std::string& key, Tree value);  // map, keeps insertion order

  // "a number 3.5", "a string \"abc\"", "a map", ...: for messages.
  std::string Describe() const;

 private:
  Kind kind_ = Kind::kNull;
  bool bool_ = false;
  double number_ = 0;
  std::string string_;
  std::vector<Tree> items_;
  std::vector<std::pair<std::string, Tree>> entries_;
  std::string path_;
};

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_TREE_H_
