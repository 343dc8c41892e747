#include "sim/json.h"

#include <gtest/gtest.h>

namespace coalesce::sim {
namespace {

TEST(JsonWriterTest, NestedCompact) {
  JsonWriter w;
  w.BeginObject().Key("a").Int(1).Key("b").BeginArray().Number(0.5).String("x\"y").EndArray();
  w.Key("c").BeginObject().EndObject().Key("d").BeginArray().EndArray().EndObject();
  EXPECT_EQ(w.str(), R"({"a":1,"b":[0.5,"x\"y"],"c":{},"d":[]})");
}

TEST(JsonWriterTest, NumbersRoundTripAndNonFiniteIsNull) {
  EXPECT_EQ(JsonWriter::FormatNumber(0.1), "0.1");
  EXPECT_EQ(JsonWriter::FormatNumber(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(JsonWriter::FormatNumber(1e300 * 1e300), "null");
}

TEST(JsonWriterTest, Pretty) {
  JsonWriter w(true);
  w.BeginObject().Key("a").BeginArray().Int(1).Int(2).EndArray().EndObject();
  EXPECT_EQ(w.str(), "{\n  \"a\": [\n    1,\n    2\n  ]\n}");
}

}  // namespace
}  // namespace coalesce::sim
