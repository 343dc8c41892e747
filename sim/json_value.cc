#include "sim/json_value.h"

#include <stdexcept>

namespace coalesce::sim {

JsonValue JsonValue::Array(std::vector<JsonValue> items) {
  JsonValue v;
  v.type_ = Type::kArray;
  v.items_ = std::move(items);
  return v;
}

JsonValue JsonValue::Object(std::vector<std::pair<std::string, JsonValue>> members) {
  JsonValue v;
  v.type_ = Type::kObject;
  for (auto& [key, value] : members) v.Set(key, std::move(value));
  return v;
}

JsonValue& JsonValue::Set(const std::string& key, JsonValue value) {
  if (type_ == Type::kNull) type_ = Type::kObject;
  if (type_ != Type::kObject) throw std::logic_error("JsonValue::Set on a non-object");
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    if (keys_[i] == key) {
      items_[i] = std::move(value);
      return *this;
    }
  }
  keys_.push_back(key);
  items_.push_back(std::move(value));
  return *this;
}

JsonValue& JsonValue::Push(JsonValue value) {
  if (type_ == Type::kNull) type_ = Type::kArray;
  if (type_ != Type::kArray) throw std::logic_error("JsonValue::Push on a non-array");
  items_.push_back(std::move(value));
  return *this;
}

const JsonValue* JsonValue::Find(const std::string& key) const {
  if (type_ != Type::kObject) return nullptr;
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    if (keys_[i] == key) return &items_[i];
  }
  return nullptr;
}

void JsonValue::Write(JsonWriter& out) const {
  switch (type_) {
    case Type::kNull: out.Null(); break;
    case Type::kBool: out.Bool(bool_); break;
    case Type::kNumber: out.Number(number_); break;
    case Type::kInt: out.Int(int_); break;
    case Type::kString: out.String(string_); break;
    case Type::kArray:
      out.BeginArray();
      for (const JsonValue& item : items_) item.Write(out);
      out.EndArray();
      break;
    case Type::kObject:
      out.BeginObject();
      for (std::size_t i = 0; i < keys_.size(); ++i) {
        out.Key(keys_[i]);
        items_[i].Write(out);
      }
      out.EndObject();
      break;
  }
}

std::string JsonValue::ToString(bool pretty) const {
  JsonWriter out(pretty);
  Write(out);
  return out.str();
}

}  // namespace coalesce::sim
