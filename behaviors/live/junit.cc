#include "behaviors/live/junit.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace coalesce::live {
namespace {

namespace fs = std::filesystem;

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", s);
  return buf;
}

std::string Attr(const std::string& name, const std::string& value) {
  return " " + name + "=\"" + XmlEscape(value) + "\"";
}

std::string Property(const std::string& name, const std::string& value) {
  return "<property" + Attr("name", name) + Attr("value", value) + "/>";
}

std::string Testcase(const RunResult& r, const CriterionResult& c) {
  std::string x = "    <testcase" + Attr("classname", "coalesce." + r.name) + Attr("name", c.text) +
                  Attr("file", r.scenario) + Attr("line", std::to_string(c.mark.line)) +
                  Attr("time", "0") + ">\n";
  x += "      <properties>" + Property("measured", c.measured) + "</properties>\n";
  if (!c.passed) {
    const std::string message = "expected " + c.text + ", measured " + c.measured;
    x += "      <failure" + Attr("message", message) + Attr("type", "expectation") + ">" +
         XmlEscape(r.scenario + ":" + std::to_string(c.mark.line) + ": " + message) + "</failure>\n";
  }
  x += "      <system-out>" + XmlEscape("measured: " + c.measured) + "</system-out>\n";
  return x + "    </testcase>\n";
}

}  // namespace

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    const auto u = static_cast<unsigned char>(ch);
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        if (u >= 0x20 || ch == '\t' || ch == '\n' || ch == '\r') out += ch;
    }
  }
  return out;
}

std::string JunitXml(const RunResult& r) {
  int failures = 0;
  for (const CriterionResult& c : r.criteria) failures += c.passed ? 0 : 1;
  const std::string counts = Attr("tests", std::to_string(r.criteria.size())) +
                             Attr("failures", std::to_string(failures)) + Attr("errors", "0");
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += "<testsuites" + Attr("name", "coalesce") + counts + Attr("time", Seconds(r.wall_seconds)) + ">\n";
  x += "  <testsuite" + Attr("name", r.name) + counts + Attr("skipped", "0") +
       Attr("time", Seconds(r.wall_seconds)) + ">\n";
  x += "    <properties>" + Property("scenario", r.scenario) + Property("seed", std::to_string(r.seed)) +
       Property("engine", r.engine) + Property("method", r.method) +
       Property("simulated_seconds", Seconds(r.simulated)) + "</properties>\n";
  for (const CriterionResult& c : r.criteria) x += Testcase(r, c);
  return x + "  </testsuite>\n</testsuites>\n";
}

void WriteJunit(const std::string& path, const RunResult& result) {
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  // A reader never sees half a report: write beside the target, then rename.
  const fs::path tmp = target.string() + ".tmp-" + std::to_string(getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << JunitXml(result);
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      throw std::runtime_error("cannot write the JUnit report " + path);
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write the JUnit report " + path + ": " + why);
  }
}

}  // namespace coalesce::live
