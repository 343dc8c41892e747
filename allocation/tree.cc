#include "allocation/tree.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace coalesce::allocation {
Tree Tree::Null(std::string path) {
  Tree t;
  t.path_ = std::move(path);
  return t;
}
Tree Tree::Bool(bool v, std::string path) {
  Tree t = Null(std::move(path));
  t.kind_ = Kind::kBool;
  t.bool_ = v;
  return t;
}
Tree Tree::Number(double v, std::string path) {
  Tree t = Null(std::move(path));
  t.kind_ = Kind::kNumber;
  t.number_ = v;
  return t;
}
Tree Tree::String(std::string v, std::string path) {
  Tree t = Null(std::move(path));
  t.kind_ = Kind::kString;
  t.string_ = std::move(v);
  return t;
}
Tree Tree::List(std::string path) {
  Tree t = Null(std::move(path));
  t.kind_ = Kind::kList;
  return t;
}
Tree Tree::Map(std::string path) {
  Tree t = Null(std::move(path));
  t.kind_ = Kind::kMap;
  return t;
}

bool Tree::AsBool() const {
  if (kind_ != Kind::kBool) throw InputError(path_, "true or false", Describe());
  return bool_;
}
double Tree::AsNumber() const {
  if (kind_ != Kind::kNumber || !std::isfinite(number_))
    throw InputError(path_, "a finite number", Describe());
  return number_;
}
long long Tree::AsInt(long long lo, long long hi) const {
  const double v = AsNumber();
  if (v != std::floor(v) || v < static_cast<double>(lo) || v > static_cast<double>(hi)) {
    throw InputError(path_,
                     "a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
                     Describe());
  }
  return static_cast<long long>(v);
}
const std::string& Tree::AsString() const {
  if (kind_ != Kind::kString) throw InputError(path_, "a string", Describe());
  return string_;
}
const std::vector<Tree>& Tree::AsList() const {
  if (kind_ != Kind::kList) throw InputError(path_, "a list", Describe());
  return items_;
}
const std::vector<std::pair<std::string, Tree>>& Tree::AsMap() const {
  if (kind_ != Kind::kMap) throw InputError(path_, "a map", Describe());
  return entries_;
}

const Tree* Tree::Find(const std::string& key) const {
  if (kind_ == Kind::kNull) return nullptr;
  for (const auto& [k, v] : AsMap()) {
    if (k == key && !v.complex_key_) return &v;
  }
  return nullptr;
}
const Tree& Tree::At(const std::string& key) const {
  const Tree* t = Find(key);
  if (t == nullptr) {
    throw InputError(path_.empty() ? key : path_ + "." + key, "a value (required key)",
                     "nothing");
  }
  return *t;
}
double Tree::NumberOr(const std::string& key, double fallback) const {
  const Tree* t = Find(key);
  return t == nullptr ? fallback : t->AsNumber();
}
std::string Tree::StringOr(const std::string& key, const std::string& fallback) const {
  const Tree* t = Find(key);
  return t == nullptr ? fallback : t->AsString();
}
bool Tree::BoolOr(const std::string& key, bool fallback) const {
  const Tree* t = Find(key);
  return t == nullptr ? fallback : t->AsBool();
}
void Tree::CheckKeys(const std::vector<std::string>& allowed) const {
  if (kind_ == Kind::kNull) return;
  for (const auto& [k, v] : AsMap()) {
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(v.path_.empty() ? k : v.path_, "one of the keys {" + list + "}",
                       "unknown key '" + k + "'");
    }
  }
}

bool Tree::is_scalar() const {
  return kind_ == Kind::kBool || kind_ == Kind::kNumber || kind_ == Kind::kString;
}
size_t Tree::size() const {
  if (kind_ == Kind::kList) return items_.size();
  return kind_ == Kind::kMap ? entries_.size() : 0;
}

std::string Tree::text() const {
  if (kind_ == Kind::kString) return string_;
  if (!text_.empty() || !is_scalar()) return text_;
  if (kind_ == Kind::kBool) return bool_ ? "true" : "false";
  std::ostringstream os;
  os << number_;
  return os.str();
}
Tree& Tree::set_text(std::string text) {
  text_ = std::move(text);
  return *this;
}
Tree& Tree::set_source(int source) {
  source_ = source;
  return *this;
}
Tree& Tree::set_complex_key(bool complex) {
  complex_key_ = complex;
  return *this;
}

Tree& Tree::Add(Tree item) {
  if (kind_ == Kind::kNull) kind_ = Kind::kList;
  items_.push_back(std::move(item));
  return items_.back();
}
Tree& Tree::Set(const std::string& key, Tree value) {
  if (kind_ == Kind::kNull) kind_ = Kind::kMap;
  for (auto& [k, v] : entries_) {
    if (k == key) {
      v = std::move(value);
      return v;
    }
  }
  return Append(key, std::move(value));
}
Tree& Tree::Append(const std::string& key, Tree value) {
  if (kind_ == Kind::kNull) kind_ = Kind::kMap;
  entries_.emplace_back(key, std::move(value));
  return entries_.back().second;
}

std::string Tree::Describe() const {
  switch (kind_) {
    case Kind::kNull:
      return "nothing";
    case Kind::kBool:
      return bool_ ? "true" : "false";
    case Kind::kNumber: {
      std::ostringstream os;
      os << "the number " << number_;
      return os.str();
    }
    case Kind::kString:
      return "the string \"" + string_ + "\"";
    case Kind::kList:
      return "a list of " + std::to_string(items_.size());
    case Kind::kMap:
      return "a map";
  }
  return "?";
}

}  // namespace coalesce::allocation
