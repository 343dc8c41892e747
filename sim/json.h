// A small streaming JSON writer for the recorder and the command line.
// Numbers print with up to 17 significant digits ("%.17g" then trimmed by
// round-trip), so equal doubles always print the same text.
#ifndef COALESCE_SIM_JSON_H_
#define COALESCE_SIM_JSON_H_

#include <string>
#include <vector>

namespace coalesce::sim {

class JsonWriter {
 public:
  // pretty: two-space indentation and newlines; otherwise one line.
  explicit JsonWriter(bool pretty = false) : pretty_(pretty) {}

  JsonWriter& BeginObject();
  JsonWriter& EndObject();
  JsonWriter& BeginArray();
  JsonWriter& EndArray();
  JsonWriter& Key(const std::string& key);
  JsonWriter& String(const std::string& s);
  JsonWriter& Number(double v);   // non-finite values print as null
  JsonWriter& Int(long long v);
  JsonWriter& Bool(bool v);
  JsonWriter& Null();

  const std::string& str() const { return out_; }

  static std::string Escape(const std::string& s);
  static std::string FormatNumber(double v);

 private:
  void BeforeValue();
  void NewLine();

  bool pretty_;
  std::string out_;
  std::vector<int> counts_;  // values written at each open level
  bool after_key_ = false;
};

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_JSON_H_
