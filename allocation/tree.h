// A small ordered document tree (null, bool, number, string, list, map) for
// method parameters, method-specific problem sections and whole problem files
// (problem_file.h). The loader builds it from YAML and records each node's key
// path; a method that rejects a node throws InputError with that path, and the
// loader turns the path into file:line:col. Keeps allocation/ free of any
// parser dependency.
//
// A tree read from a file keeps what the file wrote, so a message about it
// reads as one about the file: a scalar's text as written (`text()`: an id
// written 3 reads "3", a number written 1e308 still says so), every entry of
// a map in file order, duplicate keys and complex keys included (`Append`,
// `complex_key()`: the reader rejects them where it reads the map, as the
// YAML reader does), and a `source()` id by which the builder finds the
// node's position again. Quoting needs no flag: a quoted "3" is a string.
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

  // Where the complaint points when the thrower holds the node: its
  // Tree::source() (-1: find the position by path), and whether it is about
  // the node's key (an unknown or duplicate key) rather than its value. The
  // path alone cannot say which of two duplicate keys, or which file of a
  // scenario and its world file, is meant.
  InputError& At(int source, bool at_key = false) {
    source_ = source;
    at_key_ = at_key;
    return *this;
  }
  int source() const { return source_; }
  bool at_key() const { return at_key_; }

 private:
  std::string path_, expected_, got_;
  int source_ = -1;
  bool at_key_ = false;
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
  // A bool, number or string (null is no scalar).
  bool is_scalar() const;
  // Items of a list, entries of a map (duplicates counted), else 0.
  size_t size() const;

  // A scalar as the file wrote it; for a tree built in code, the string, or
  // the number or bool written out. Empty for null, lists and maps.
  std::string text() const;
  Tree& set_text(std::string text);
  // The builder's id for the node's position in its source; -1: none.
  int source() const { return source_; }
  Tree& set_source(int source);
  // This node is the value of a map entry whose key is not a plain scalar
  // (YAML `? [a, b] : v`); its key reads "?" and Find never matches it.
  bool complex_key() const { return complex_key_; }
  Tree& set_complex_key(bool complex);

  // Typed access; each throws InputError(path, expected, what it is).
  bool AsBool() const;
  double AsNumber() const;
  // The number as stored, finite or not (0 unless a number): for a reader
  // with messages of its own (tree_reader.h).
  double raw_number() const { return number_; }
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
  // Map: adds the entry even when the key is there already (a file's map as
  // written; Find returns the first).
  Tree& Append(const std::string& key, Tree value);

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
  std::string text_;  // a file's scalar as written; empty: built in code
  int source_ = -1;
  bool complex_key_ = false;
};

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_TREE_H_
