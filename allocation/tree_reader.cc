#include "allocation/tree_reader.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

namespace coalesce::allocation::read {
namespace {

// A string echoed in a message stays one readable line (Shorten,
// DescribeString; the YAML reader uses the same).
constexpr size_t kMaxEcho = 160;
constexpr size_t kEchoHead = 120;

// The first kEchoHead bytes of `s`, never splitting a UTF-8 sequence.
std::string Head(const std::string& s) {
  size_t cut = std::min(kEchoHead, s.size());
  while (cut > 0 && cut < s.size() && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
  return s.substr(0, cut);
}

std::string KeyOf(const std::pair<std::string, Tree>& entry) {
  return entry.second.complex_key() ? "?" : entry.first;
}

}  // namespace

std::string Shorten(const std::string& s) {
  if (s.size() <= kMaxEcho) return s;
  return Head(s) + "... (" + std::to_string(s.size()) + " characters)";
}

std::string DescribeString(const std::string& s) {
  if (s.size() > kMaxEcho) {
    return "the string \"" + Head(s) + "...\" (" + std::to_string(s.size()) + " characters)";
  }
  return "the string \"" + s + "\"";
}

std::string FormatNumber(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string JoinPath(const std::string& parent, const std::string& key) {
  if (parent.empty()) return key;
  if (!key.empty() && key[0] == '[') return parent + key;
  return parent + "." + key;
}

std::string Describe(const Tree& n) {
  switch (n.kind()) {
    case Tree::Kind::kNull:
      return "nothing";
    case Tree::Kind::kMap:
      return "a map";
    case Tree::Kind::kList:
      return "a list of " + std::to_string(n.size());
    case Tree::Kind::kBool:
      return n.AsBool() ? "true" : "false";
    case Tree::Kind::kNumber:
      return "the number " + FormatNumber(n.raw_number());
    case Tree::Kind::kString:
      break;
  }
  return DescribeString(n.AsString());
}

void Fail(const Tree& n, const std::string& expected) { Fail(n, expected, Describe(n)); }
void Fail(const Tree& n, const std::string& expected, const std::string& got) {
  throw InputError(n.path(), expected, got).At(n.source());
}

const Tree* Find(const Tree& n, const std::string& key) {
  if (n.is_null()) return nullptr;
  if (!n.is_map()) Fail(n, "a map");
  return n.Find(key);
}

const Tree& Get(const Tree& n, const std::string& key) {
  if (const Tree* t = Find(n, key)) return *t;
  throw InputError(JoinPath(n.path(), key), "a value (required key)", "nothing").At(n.source());
}

void CheckKeys(const Tree& n, const std::vector<std::string>& allowed) {
  if (n.is_null()) return;
  if (!n.is_map()) Fail(n, "a map");
  for (const auto& entry : n.AsMap()) {
    const std::string key = KeyOf(entry);
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    throw InputError(JoinPath(n.path(), key), "one of the keys {" + list + "}",
                     "unknown key '" + key + "'")
        .At(entry.second.source(), true);
  }
}

const std::vector<std::pair<std::string, Tree>>& Entries(const Tree& n) {
  static const std::vector<std::pair<std::string, Tree>> kNone;
  if (n.is_null()) return kNone;
  if (!n.is_map()) Fail(n, "a map");
  std::set<std::string> seen;  // a map of many keys stays linear
  for (const auto& entry : n.AsMap()) {
    const int at = entry.second.source();
    if (entry.second.complex_key()) {
      throw InputError(n.path(), "a plain key", "a complex key").At(at, true);
    }
    if (!seen.insert(entry.first).second) {
      throw InputError(JoinPath(n.path(), entry.first), "a key given once", "a duplicate key")
          .At(at, true);
    }
  }
  return n.AsMap();
}

const std::vector<Tree>& Items(const Tree& n) {
  if (!n.is_list()) Fail(n, "a list");
  return n.AsList();
}

void CheckPlainKeys(const Tree& n) {
  if (n.is_map()) {
    for (const auto& [key, value] : Entries(n)) CheckPlainKeys(value);
  } else if (n.is_list()) {
    for (const Tree& item : n.AsList()) CheckPlainKeys(item);
  }
}

double Number(const Tree& n) {
  if (n.kind() != Tree::Kind::kNumber) Fail(n, "a number");
  const double v = n.raw_number();
  if (!std::isfinite(v)) Fail(n, "a finite number");
  return v;
}
double PositiveNumber(const Tree& n) {
  const double v = Number(n);
  if (!(v > 0)) Fail(n, "a positive number");
  return v;
}
double NonNegativeNumber(const Tree& n) {
  const double v = Number(n);
  if (v < 0) Fail(n, "a number >= 0");
  return v;
}
double NumberIn(const Tree& n, double lo, double hi) {
  const double v = Number(n);
  if (v < lo || v > hi) {
    Fail(n, "a number in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]");
  }
  return v;
}
long long Int(const Tree& n, long long lo, long long hi) {
  const bool number = n.kind() == Tree::Kind::kNumber;
  const double v = number ? n.raw_number() : 0;
  if (!number || !std::isfinite(v) || v != std::floor(v) || v < static_cast<double>(lo) ||
      v > static_cast<double>(hi)) {
    Fail(n, "a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return static_cast<long long>(v);
}
bool Bool(const Tree& n) {
  if (n.kind() != Tree::Kind::kBool) Fail(n, "true or false");
  return n.AsBool();
}
std::string String(const Tree& n) {
  if (!n.is_scalar()) Fail(n, "a string");
  return n.text();
}
std::string OneOf(const Tree& n, const std::vector<std::string>& choices) {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : "|") + c;
  if (!n.is_scalar()) Fail(n, list);
  const std::string s = n.text();
  if (std::find(choices.begin(), choices.end(), s) == choices.end()) Fail(n, list);
  return s;
}
std::vector<double> Numbers(const Tree& n, size_t count) {
  const std::string want =
      count == 0 ? "a list of numbers" : "a list of " + std::to_string(count) + " numbers";
  if (!n.is_list() || (count != 0 && n.size() != count)) Fail(n, want);
  std::vector<double> out;
  for (const Tree& item : n.AsList()) out.push_back(Number(item));
  return out;
}
std::vector<std::string> Strings(const Tree& n) {
  if (!n.is_list()) Fail(n, "a list of strings");
  std::vector<std::string> out;
  for (const Tree& item : n.AsList()) out.push_back(String(item));
  return out;
}

}  // namespace coalesce::allocation::read
