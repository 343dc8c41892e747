// Strict reading of a Tree that came from a file (Tree's text(), Append and
// source(), tree.h), with the messages the YAML reader gives
// (sim/yaml_file.h's Node), so a loader that moved from sim::Node to Tree
// says byte for byte what it said: "expected a number, got the string
// \"3m\"". Tree's own accessors (AsNumber, ...) keep the wording methods
// give for their parameters. Every error is an InputError pointing at the
// node (At(source)) or, for key errors, at its key.
#ifndef COALESCE_ALLOCATION_TREE_READER_H_
#define COALESCE_ALLOCATION_TREE_READER_H_

#include <string>
#include <utility>
#include <vector>

#include "allocation/tree.h"

namespace coalesce::allocation::read {

// Joins key paths: JoinPath("robots[2]", "pose") == "robots[2].pose".
std::string JoinPath(const std::string& parent, const std::string& key);

// "the string \"x\"" (long strings cut), "the number 3", "true", "a list of 2",
// "a map", "nothing".
std::string Describe(const Tree& n);

// How messages echo a file's text, shared with the YAML reader
// (sim/yaml_file.cc) so both say the same: an echoed path or value stays one
// readable line (cut after 120 bytes when longer than 160, never inside a
// UTF-8 sequence); a string as got; a number as printed.
std::string Shorten(const std::string& s);
std::string DescribeString(const std::string& s);
std::string FormatNumber(double v);
[[noreturn]] void Fail(const Tree& n, const std::string& expected);
[[noreturn]] void Fail(const Tree& n, const std::string& expected, const std::string& got);

// Map access. Find: nullptr when absent or `n` is null; Get: InputError at
// `n` when absent.
const Tree* Find(const Tree& n, const std::string& key);
const Tree& Get(const Tree& n, const std::string& key);
// Unknown keys are errors, reported at the key.
void CheckKeys(const Tree& n, const std::vector<std::string>& allowed);
// The entries, after rejecting complex and duplicate keys.
const std::vector<std::pair<std::string, Tree>>& Entries(const Tree& n);
const std::vector<Tree>& Items(const Tree& n);  // a list
// Entries() over the whole subtree, in the order a section handed whole to a
// method is checked (sim::Node::ToTree).
void CheckPlainKeys(const Tree& n);

double Number(const Tree& n);  // finite
double PositiveNumber(const Tree& n);
double NonNegativeNumber(const Tree& n);
double NumberIn(const Tree& n, double lo, double hi);
long long Int(const Tree& n, long long lo, long long hi);
bool Bool(const Tree& n);
std::string String(const Tree& n);  // any scalar, as written
std::string OneOf(const Tree& n, const std::vector<std::string>& choices);
// A list of exactly `count` finite numbers (0: any length).
std::vector<double> Numbers(const Tree& n, size_t count);
std::vector<std::string> Strings(const Tree& n);

}  // namespace coalesce::allocation::read

#endif  // COALESCE_ALLOCATION_TREE_READER_H_
