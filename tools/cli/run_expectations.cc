#include "tools/cli/run_expectations.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace coalesce::cli {
namespace {

std::string Fmt(double v, const char* unit) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g%s%s", v, *unit ? " " : "", unit);
  return buf;
}

void CheckBound(const allocation::Tree& check, const std::string& key, const std::string& who,
                const char* unit, double measured, const Mark& mark,
                std::vector<CriterionResult>& out) {
  const allocation::Tree* bound = check.Find(key);
  if (bound == nullptr) return;
  const std::string name = key == "rotation_deg" ? "rotation" : key;
  if (const allocation::Tree* min = bound->Find("min")) {
    out.push_back({who + " " + name + " >= " + Fmt(min->AsNumber(), unit), Fmt(measured, unit),
                   measured >= min->AsNumber(), mark});
  }
  if (const allocation::Tree* max = bound->Find("max")) {
    out.push_back({who + " " + name + " <= " + Fmt(max->AsNumber(), unit), Fmt(measured, unit),
                   measured <= max->AsNumber(), mark});
  }
}

}  // namespace

std::vector<CriterionResult> EvaluateRunExpectations(
    const Scenario& scenario, const std::vector<sim::BodyMotion>& motions,
    const std::vector<behaviors::TaskRecord>& tasks) {
  std::vector<CriterionResult> out;
  for (const RunExpectation& e : scenario.expect) {
    const allocation::Tree& c = e.check;
    if (const allocation::Tree* outcome = c.Find("outcome")) {
      const std::string id = c.At("task").AsString();
      std::string measured = "never announced";
      for (const behaviors::TaskRecord& t : tasks) {
        if (t.id != id) continue;
        measured = behaviors::TaskStateName(t.state);
        if (!t.reason.empty()) measured += ": " + t.reason;
      }
      const std::string want = outcome->AsString();
      out.push_back({"task " + id + " " + want, measured, measured.rfind(want, 0) == 0, e.mark});
      if (const allocation::Tree* coalition = c.Find("coalition")) {
        // The coalition the live round formed, as a set of robot ids.
        std::vector<std::string> expected, got;
        for (const allocation::Tree& r : coalition->AsList()) expected.push_back(r.AsString());
        bool found = false;
        for (const behaviors::TaskRecord& t : tasks) {
          if (t.id == id) {
            got = t.coalition;
            found = true;
          }
        }
        std::sort(expected.begin(), expected.end());
        std::sort(got.begin(), got.end());
        auto list = [](const std::vector<std::string>& v) {
          std::string text;
          for (const std::string& r : v) text += (text.empty() ? "" : ", ") + r;
          return "[" + text + "]";
        };
        out.push_back({"task " + id + " coalition " + list(expected),
                       found ? list(got) : "never announced", found && got == expected, e.mark});
      }
      if (const allocation::Tree* score = c.Find("score")) {
        // The method's score of the live allocation (coalition quality, ...).
        const double want_score = score->At("approx").AsNumber();
        const allocation::Tree* tol_node = score->Find("tol");
        const double tol = tol_node != nullptr ? tol_node->AsNumber() : 1e-9;
        double got = 0;
        bool found = false;
        for (const behaviors::TaskRecord& t : tasks) {
          if (t.id == id && t.allocated_at >= 0) {
            got = t.score;
            found = true;
          }
        }
        char buf[96];
        std::snprintf(buf, sizeof buf, "task %s score %.10g +- %.3g", id.c_str(), want_score, tol);
        out.push_back({buf, found ? Fmt(got, "") : "never allocated",
                       found && std::abs(got - want_score) <= tol, e.mark});
      }
      continue;
    }
    const bool is_object = c.Find("object") != nullptr;
    const std::string id = is_object ? c.At("object").AsString() : c.At("robot").AsString();
    const sim::BodyMotion* motion = nullptr;
    for (const sim::BodyMotion& m : motions) {
      if (m.id == id && (m.kind == sim::BodyKind::kObject) == is_object) motion = &m;
    }
    if (motion == nullptr) {
      out.push_back({id + " recorded", "not recorded", false, e.mark});
      continue;
    }
    CheckBound(c, "displacement", id, "m", motion->displacement, e.mark, out);
    CheckBound(c, "rotation_deg", id, "deg", std::abs(motion->rotation) * 180.0 / M_PI, e.mark, out);
    CheckBound(c, "distance", id, "m", motion->distance, e.mark, out);
    if (const allocation::Tree* p = c.Find("position")) {
      const double x = p->AsList()[0].AsNumber(), y = p->AsList()[1].AsNumber();
      const double within = c.At("within").AsNumber();
      const double d = std::hypot(motion->last.x - x, motion->last.y - y);
      out.push_back({id + " ends within " + Fmt(within, "m") + " of (" + Fmt(x, "") + ", " +
                         Fmt(y, "") + ")",
                     Fmt(d, "m") + " away", d <= within, e.mark});
    }
  }
  return out;
}

sim::JsonValue CriteriaJson(const std::vector<CriterionResult>& results) {
  sim::JsonValue list = sim::JsonValue::Array();
  for (const CriterionResult& r : results) {
    list.Push(sim::JsonValue::Object({{"criterion", r.text},
                                      {"measured", r.measured},
                                      {"passed", r.passed},
                                      {"line", r.mark.line}}));
  }
  return list;
}

}  // namespace coalesce::cli
