// A small JSON value tree for the parts of summary.json and events.jsonl that
// other code builds (tasks, allocations, expectations, event fields). Object
// members keep insertion order, so output text is deterministic.
#ifndef COALESCE_SIM_JSON_VALUE_H_
#define COALESCE_SIM_JSON_VALUE_H_

#include <cstddef>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "sim/json.h"

namespace coalesce::sim {

class JsonValue {
 public:
  enum class Type { kNull, kBool, kNumber, kInt, kString, kArray, kObject };

  JsonValue() = default;  // null
  JsonValue(std::nullptr_t) {}
  JsonValue(bool b) : type_(Type::kBool), bool_(b) {}
  JsonValue(double v) : type_(Type::kNumber), number_(v) {}
  template <typename T,
            std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  JsonValue(T v) : type_(Type::kInt), int_(static_cast<long long>(v)) {}
  JsonValue(const char* s) : type_(Type::kString), string_(s) {}
  JsonValue(std::string s) : type_(Type::kString), string_(std::move(s)) {}

  static JsonValue Array(std::vector<JsonValue> items = {});
  // Members in the given order; a repeated key keeps the last value in the
  // first key's place.
  static JsonValue Object(std::vector<std::pair<std::string, JsonValue>> members = {});

  // Object: sets `key` (replacing its value in place if present; a null value
  // first becomes an empty object). Returns *this to chain.
  JsonValue& Set(const std::string& key, JsonValue value);
  // Array: appends (a null value first becomes an empty array).
  JsonValue& Push(JsonValue value);

  Type type() const { return type_; }
  bool IsObject() const { return type_ == Type::kObject; }
  // Object member or nullptr.
  const JsonValue* Find(const std::string& key) const;
  const std::vector<std::string>& keys() const { return keys_; }
  // Array items, or object values in key order.
  const std::vector<JsonValue>& items() const { return items_; }
  double number() const { return type_ == Type::kInt ? static_cast<double>(int_) : number_; }
  const std::string& string() const { return string_; }

  void Write(JsonWriter& out) const;
  std::string ToString(bool pretty = false) const;

 private:
  Type type_ = Type::kNull;
  bool bool_ = false;
  double number_ = 0;
  long long int_ = 0;
  std::string string_;
  std::vector<std::string> keys_;   // kObject
  std::vector<JsonValue> items_;    // kArray items or kObject values
};

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_JSON_VALUE_H_
