#include "behaviors/live/run_expectations.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "allocation/model.h"
#include "behaviors/live/expectations.h"

namespace coalesce::live {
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

// The tally's names and the members they read, in TaskCounts' order.
struct CountField {
  const char* name;
  int behaviors::TaskCounts::*field;
};
constexpr CountField kCountFields[] = {
    {"completed", &behaviors::TaskCounts::completed},
    {"failed", &behaviors::TaskCounts::failed},
    {"completed_despite_faults", &behaviors::TaskCounts::completed_despite_faults},
    {"faults_injected", &behaviors::TaskCounts::faults_injected},
    {"faults_detected", &behaviors::TaskCounts::faults_detected},
    {"repairs", &behaviors::TaskCounts::repairs},
    {"unassigned", &behaviors::TaskCounts::unassigned},
};

}  // namespace

const std::vector<std::string>& FaultCountNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const CountField& f : kCountFields) n.push_back(f.name);
    return n;
  }();
  return names;
}

int FaultCount(const behaviors::TaskCounts& counts, const std::string& name) {
  for (const CountField& f : kCountFields) {
    if (name == f.name) return counts.*f.field;
  }
  return -1;
}

std::vector<CriterionResult> EvaluateRunExpectations(
    const Scenario& scenario, const std::vector<sim::BodyMotion>& motions,
    const std::vector<behaviors::TaskRecord>& tasks, const behaviors::TaskCounts* counts,
    const std::string& method) {
  std::vector<CriterionResult> out;
  for (const RunExpectation& e : scenario.expect) {
    const allocation::Tree& c = e.check;
    if (const allocation::Tree* m = c.Find("method"); m != nullptr && m->AsString() != method) continue;
    if (c.Find("reference")) continue;  // judged while the run goes (reference.h)
    if (const allocation::Tree* measured = c.Find("measured")) {
      const std::string id = c.At("task").AsString();
      const behaviors::TaskRecord* rec = nullptr;
      for (const behaviors::TaskRecord& t : tasks) {
        if (t.id == id) rec = &t;
      }
      for (const auto& [name, bound] : measured->AsMap()) {
        std::string text;
        const double* value = nullptr;
        if (rec != nullptr) {
          const auto it = rec->measured.find(name);
          if (it != rec->measured.end()) value = &it->second;
        }
        if (value == nullptr) {
          MatchNumber(bound, 0, &text);
          const std::string why = rec == nullptr ? "never announced"
                                                 : std::string("not measured (") +
                                                       behaviors::TaskOutcome(*rec) + ")";
          out.push_back({"task " + id + " " + name + " " + text, why, false, e.mark});
          continue;
        }
        const bool ok = MatchNumber(bound, *value, &text);
        out.push_back({"task " + id + " " + name + " " + text, Fmt(*value, ""), ok, e.mark});
      }
      continue;
    }
    if (const allocation::Tree* faults = c.Find("faults")) {
      for (const auto& entry : faults->AsMap()) {
        const std::string& name = entry.first;
        if (counts == nullptr) {
          out.push_back({"tasks " + name, "no live loop (no tasks)", false, e.mark});
          continue;
        }
        CheckBound(*faults, name, "tasks", "", FaultCount(*counts, name), e.mark, out);
      }
      continue;
    }
    if (const allocation::Tree* outcome = c.Find("outcome")) {
      const std::string id = c.At("task").AsString();
      std::string measured = "never announced";
      for (const behaviors::TaskRecord& t : tasks) {
        if (t.id != id) continue;
        measured = behaviors::TaskOutcome(t);
        if (!t.reason.empty()) measured += ": " + t.reason;
      }
      const std::string want = outcome->AsString();
      bool passed = measured.rfind(want, 0) == 0;
      std::string text = "task " + id + " " + want;
      if (const allocation::Tree* reason = c.Find("reason")) {
        // The reason is a phrase the measured reason must contain.
        text += " (reason contains \"" + reason->AsString() + "\")";
        passed = passed && measured.find(reason->AsString()) != std::string::npos;
      }
      out.push_back({text, measured, passed, e.mark});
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

std::vector<CriterionResult> EvaluateLiveAllocation(
    const ProblemFile& problem, const std::string& method,
    const std::vector<behaviors::TaskRecord>& tasks) {
  // The live coalitions as one allocation result, in the problem's indices.
  allocation::Result live;
  // Plan steps the live loop added (find-entity:...) follow the problem's
  // tasks; no allocation criterion names them.
  for (size_t t = 0; t < tasks.size() && t < problem.problem.tasks.size(); ++t) {
    if (tasks[t].coalition.empty()) continue;
    allocation::Assignment a;
    a.task = static_cast<int>(t);
    for (const std::string& id : tasks[t].coalition) {
      a.robots.push_back(problem.problem.RobotIndex(id));
    }
    std::sort(a.robots.begin(), a.robots.end());
    a.score = tasks[t].score;
    a.score_name = tasks[t].score_name;
    a.leader = tasks[t].leader.empty() ? -1 : problem.problem.RobotIndex(tasks[t].leader);
    for (const auto& [slot, id] : tasks[t].slots) a.slots[slot] = problem.problem.RobotIndex(id);
    live.assignments.push_back(std::move(a));
  }
  MeasuredAllocation measured;
  measured.problem = &problem.problem;
  measured.result = &live;
  measured.total_value = allocation::TotalValue(problem.problem, live);
  std::vector<CriterionResult> out;
  for (const AllocationExpectation& e : problem.expectations) {
    // Another method's or parameters' expectation, or one on the method's
    // statistics, is about a one-shot allocation: `coalesce allocate` checks it.
    // An entry without a method is about the file's method (optimal when
    // it names none), not about a method a run was told to use instead.
    const std::string& file_method = problem.method.empty() ? kDefaultMethod : problem.method;
    if ((e.method.empty() ? file_method : e.method) != method || !e.params.is_null() ||
        e.check.Find("stats")) {
      continue;
    }
    const ExpectationOutcome o = EvaluateExpectation(e.check, measured);
    out.push_back({"live allocation: " + o.expected, o.measured, o.pass, e.mark});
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

}  // namespace coalesce::live
