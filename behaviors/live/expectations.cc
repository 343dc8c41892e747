#include "behaviors/live/expectations.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

namespace coalesce::live {
namespace {

using allocation::Assignment;
using allocation::Tree;

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// An id as written: a string, or an index (the explicit form).
int RefIndex(const Tree& t, bool robot, const allocation::Problem& p) {
  if (t.kind() == Tree::Kind::kNumber) return static_cast<int>(t.AsNumber());
  return robot ? p.RobotIndex(t.AsString()) : p.TaskIndex(t.AsString());
}

std::string RobotList(const allocation::Problem& p, const std::vector<int>& robots) {
  std::string s = "[";
  for (size_t i = 0; i < robots.size(); ++i) {
    s += (i ? ", " : "") + (robots[i] >= 0 && robots[i] < static_cast<int>(p.robots.size())
                                ? p.robots[robots[i]].id
                                : std::to_string(robots[i]));
  }
  return s + "]";
}

std::optional<double> StatValue(const allocation::Stats& s, const std::string& name) {
  if (name == "generated") return static_cast<double>(s.generated);
  if (name == "evaluated") return static_cast<double>(s.evaluated);
  if (name == "feasible") return static_cast<double>(s.feasible);
  if (name == "executable") return static_cast<double>(s.executable);
  if (name == "messages") return static_cast<double>(s.messages);
  if (name == "message_bytes") return static_cast<double>(s.message_bytes);
  auto it = s.extra.find(name);
  if (it != s.extra.end()) return it->second;
  return std::nullopt;
}

}  // namespace

bool MatchNumber(const Tree& m, double value, std::string* text) {
  if (m.kind() == Tree::Kind::kNumber) {
    const double want = m.AsNumber();
    if (text) *text = Num(want);
    return std::fabs(value - want) <= 1e-9 * (1 + std::fabs(want));
  }
  std::string t;
  bool ok = true;
  if (const Tree* a = m.Find("approx")) {
    const double tol = m.NumberOr("tol", 1e-6);
    t = Num(a->AsNumber()) + " +- " + Num(tol);
    ok = ok && std::fabs(value - a->AsNumber()) <= tol;
  }
  if (const Tree* lo = m.Find("min")) {
    t += (t.empty() ? ">= " : ", >= ") + Num(lo->AsNumber());
    ok = ok && value >= lo->AsNumber();
  }
  if (const Tree* hi = m.Find("max")) {
    t += (t.empty() ? "<= " : ", <= ") + Num(hi->AsNumber());
    ok = ok && value <= hi->AsNumber();
  }
  if (text) *text = t;
  return ok;
}

ExpectationOutcome EvaluateExpectation(const Tree& check, const MeasuredAllocation& m) {
  const allocation::Problem& p = *m.problem;
  const allocation::Result& r = *m.result;
  ExpectationOutcome out;
  out.pass = true;
  const auto add = [&out](bool pass, const std::string& expected, const std::string& measured) {
    out.pass = out.pass && pass;
    out.expected += (out.expected.empty() ? "" : "; ") + expected;
    out.measured += (out.measured.empty() ? "" : "; ") + measured;
  };

  if (const Tree* task_ref = check.Find("task")) {
    const int task = RefIndex(*task_ref, false, p);
    const std::string tid = "task " + (task >= 0 && task < static_cast<int>(p.tasks.size())
                                           ? p.tasks[task].id
                                           : std::to_string(task));
    const Assignment* a = nullptr;
    for (const Assignment& x : r.assignments) {
      if (x.task == task) a = &x;
    }
    const std::string got = a ? tid + " robots " + RobotList(p, a->robots) : tid + " unassigned";
    bool any = false;
    if (const Tree* u = check.Find("unassigned")) {
      any = true;
      const bool want = u->AsBool();
      add((a == nullptr) == want, tid + (want ? " unassigned" : " assigned"), got);
    }
    if (const Tree* robots = check.Find("robots")) {
      any = true;
      std::vector<int> want;
      for (const Tree& t : robots->AsList()) want.push_back(RefIndex(t, true, p));
      std::sort(want.begin(), want.end());
      std::vector<int> have = a ? a->robots : std::vector<int>{};
      std::sort(have.begin(), have.end());
      add(a != nullptr && have == want, tid + " robots " + RobotList(p, want), got);
    }
    if (const Tree* leader = check.Find("leader")) {
      any = true;
      const int want = RefIndex(*leader, true, p);
      const std::string have = a == nullptr   ? "unassigned"
                               : a->leader < 0 ? "no leader"
                                               : p.robots[a->leader].id;
      add(a != nullptr && a->leader == want, tid + " leader " + p.robots[want].id,
          tid + " leader " + have);
    }
    if (const Tree* score = check.Find("score")) {
      any = true;
      std::string text;
      const bool ok = a != nullptr && MatchNumber(*score, a->score, &text);
      if (a == nullptr) MatchNumber(*score, 0, &text);
      add(ok, tid + " score " + text,
          a ? tid + " " + (a->score_name.empty() ? "score" : a->score_name) + " " + Num(a->score)
            : got);
    }
    if (const Tree* size = check.Find("size")) {
      any = true;
      std::string text;
      const double have = a ? static_cast<double>(a->robots.size()) : 0;
      const bool ok = MatchNumber(*size, have, &text) && a != nullptr;
      add(ok, tid + " size " + text,
          a ? tid + " size " + Num(have) : got);
    }
    if (const Tree* slots = check.Find("slots")) {
      any = true;
      for (const auto& [slot, who] : slots->AsMap()) {
        const int want = RefIndex(who, true, p);
        int have = -1;
        if (a) {
          auto it = a->slots.find(slot);
          if (it != a->slots.end()) have = it->second;
        }
        add(have == want && a != nullptr, tid + " slot " + slot + " " + p.robots[want].id,
            tid + " slot " + slot + " " + (have < 0 ? std::string("unfilled") : p.robots[have].id));
      }
    }
    if (!any) add(a != nullptr, tid + " assigned", got);
  }
  if (const Tree* stats = check.Find("stats")) {
    for (const auto& [name, matcher] : stats->AsMap()) {
      std::string text;
      const auto v = StatValue(r.stats, name);
      const bool ok = v.has_value() && MatchNumber(matcher, *v, &text);
      if (!v) MatchNumber(matcher, 0, &text);
      add(ok, "stats." + name + " " + text,
          "stats." + name + " " + (v ? Num(*v) : std::string("not reported")));
    }
  }
  if (const Tree* total = check.Find("total_value")) {
    std::string text;
    const bool ok = MatchNumber(*total, m.total_value, &text);
    add(ok, "total_value " + text,
        "total_value " + Num(m.total_value));
  }
  return out;
}

}  // namespace coalesce::live
