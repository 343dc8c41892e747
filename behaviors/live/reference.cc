#include "behaviors/live/reference.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <utility>

#include "sim/geometry.h"
#include "sim/json.h"

namespace coalesce::live {
namespace {

namespace fs = std::filesystem;

std::string Fixed(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

std::string Short(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

[[noreturn]] void Malformed(const std::string& file, int line, const std::string& what) {
  throw std::runtime_error(file + ":" + std::to_string(line) + ": " + what);
}

double ParseNumber(const std::string& s, const std::string& file, int line) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v)) Malformed(file, line, "expected a number, got \"" + s + "\"");
  return v;
}

// A trajectories.csv id field: plain, or quoted with "" for a quote.
std::string Unquote(const std::string& field) {
  if (field.size() < 2 || field.front() != '"' || field.back() != '"') return field;
  std::string out;
  for (size_t i = 1; i + 1 < field.size(); ++i) {
    out += field[i];
    if (field[i] == '"' && field[i + 1] == '"') ++i;
  }
  return out;
}

// t,id,x,y,theta: the id is whatever lies between the first comma and the
// last three, so an id with a comma still reads.
void ReadTrajectories(const std::string& file, ReferenceRun& out) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot be read");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    if (++n == 1 || line.empty()) continue;  // the header
    std::vector<size_t> commas;
    for (size_t i = 0; i < line.size(); ++i) {
      if (line[i] == ',') commas.push_back(i);
    }
    if (commas.size() < 4) Malformed(file, n, "expected t,id,x,y,theta");
    const size_t c1 = commas.front(), c3 = commas[commas.size() - 3], c4 = commas[commas.size() - 2],
                 c5 = commas.back();
    const double t = ParseNumber(line.substr(0, c1), file, n);
    ReferenceRun::Row row{Unquote(line.substr(c1 + 1, c3 - c1 - 1)),
                          ParseNumber(line.substr(c3 + 1, c4 - c3 - 1), file, n),
                          ParseNumber(line.substr(c4 + 1, c5 - c4 - 1), file, n),
                          ParseNumber(line.substr(c5 + 1), file, n)};
    if (out.frames.empty() || out.frames.back().time != t) {
      if (!out.frames.empty() && t < out.frames.back().time) Malformed(file, n, "rows out of time order");
      out.frames.push_back({t, {}});
    }
    out.frames.back().rows.push_back(std::move(row));
  }
}

// {"t":T,REST}: T, and "{REST}" to compare with the run's event text.
void ReadEvents(const std::string& file, ReferenceRun& out) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot be read");
  std::string line;
  int n = 0;
  const std::string head = "{\"t\":";
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    const size_t comma = line.find(',');
    if (line.rfind(head, 0) != 0 || comma == std::string::npos) Malformed(file, n, "expected {\"t\":T,...}");
    const double t = ParseNumber(line.substr(head.size(), comma - head.size()), file, n);
    out.events.push_back({t, "{" + line.substr(comma + 1)});
  }
}

// The run's event as the reference's text (the line RunOutput writes,
// without "t").
std::string EventText(const RunEvent& e) {
  sim::JsonWriter w;
  w.BeginObject().Key("type").String(e.type);
  for (size_t i = 0; i < e.fields.keys().size(); ++i) {
    w.Key(e.fields.keys()[i]);
    e.fields.items()[i].Write(w);
  }
  w.EndObject();
  return w.str();
}

// The body an event is about: its robot, first contact body, task's first
// robot or task, from the event's text.
std::string EventBody(const std::string& text) {
  for (const char* key : {"\"robot\":\"", "\"a\":\"", "\"robots\":[\"", "\"task\":\""}) {
    const size_t at = text.find(key);
    if (at == std::string::npos) continue;
    const size_t from = at + std::string(key).size();
    return text.substr(from, text.find('"', from) - from);
  }
  return "";
}

}  // namespace

ReferenceRun LoadReferenceRun(const std::string& dir) {
  ReferenceRun out;
  out.dir = dir;
  if (!fs::is_directory(dir)) throw std::runtime_error(dir + ": no such folder");
  ReadTrajectories((fs::path(dir) / "trajectories.csv").string(), out);
  ReadEvents((fs::path(dir) / "events.jsonl").string(), out);
  if (out.frames.empty()) throw std::runtime_error(dir + "/trajectories.csv: no rows");
  return out;
}

std::string ResolveReferenceDir(const std::string& scenario_path, const std::string& dir) {
  if (fs::path(dir).is_absolute()) return dir;
  return (fs::path(scenario_path).parent_path() / dir).lexically_normal().string();
}

std::string DivergenceText(const Divergence& d) {
  std::string s = "t = " + Fixed(d.time) + " s";
  if (!d.body.empty()) s += ", body " + d.body;
  s += ", " + d.quantity + ": reference " + d.reference + ", actual " + d.actual;
  if (!d.tolerance.empty()) s += " (tolerance " + d.tolerance + ")";
  return s;
}

ReferenceCheck::ReferenceCheck(ReferenceRun reference, ReferenceTolerances tolerances, Mark mark)
    : reference_(std::move(reference)), tolerances_(tolerances), mark_(std::move(mark)) {}

void ReferenceCheck::OnStart(const Run& run) {
  const std::vector<sim::BodyState>& bodies = run.World().Bodies();
  for (size_t i = 0; i < bodies.size(); ++i) body_of_[bodies[i].id] = i;
}

void ReferenceCheck::Diverge(Divergence d) {
  if (!first_) first_ = std::move(d);
}

void ReferenceCheck::OnEvent(const Run& /*run*/, const RunEvent& event) {
  if (first_) return;
  const std::string text = EventText(event);
  if (next_event_ >= reference_.events.size()) {
    Diverge({event.time, EventBody(text), "event", "no further event", text, ""});
    return;
  }
  const ReferenceRun::Event& want = reference_.events[next_event_++];
  if (want.text != text) {
    Diverge({want.time, EventBody(want.text), "event", want.text + " at " + Fixed(want.time) + " s",
             text + " at " + Fixed(event.time) + " s", ""});
  } else if (std::abs(want.time - event.time) > tolerances_.time) {
    Diverge({want.time, EventBody(text), "event time", Fixed(want.time) + " s", Fixed(event.time) + " s",
             Short(tolerances_.time) + " s"});
  }
}

void ReferenceCheck::OnStep(const Run& run) {
  if (first_) return;
  const double t = run.Time();
  const double half = 0.5 * run.Settings().world.physics.time_step;
  // A reference event the run has gone past without emitting it.
  if (next_event_ < reference_.events.size()) {
    const ReferenceRun::Event& want = reference_.events[next_event_];
    if (want.time + tolerances_.time + 1e-9 < t) {
      Diverge({want.time, EventBody(want.text), "event", want.text, "none by " + Fixed(t) + " s", ""});
      return;
    }
  }
  // Frames at this step's instant (a run with a coarser step skips some).
  while (next_frame_ < reference_.frames.size() && reference_.frames[next_frame_].time <= t + half) {
    const ReferenceRun::Frame& frame = reference_.frames[next_frame_++];
    if (std::abs(frame.time - t) <= half + 1e-12) ComparePoses(frame, run);
  }
}

// The body and quantity off by most beyond its tolerance at this frame: a
// changed controller shows as its own robot, not a bystander it nudged.
void ReferenceCheck::ComparePoses(const ReferenceRun::Frame& frame, const Run& run) {
  ++frames_compared_;
  const std::vector<sim::BodyState>& bodies = run.World().Bodies();
  std::optional<Divergence> worst;
  double worst_excess = 0;
  for (const ReferenceRun::Row& row : frame.rows) {
    const auto it = body_of_.find(row.id);
    if (it == body_of_.end()) {
      Diverge({frame.time, row.id, "presence", "recorded", "no such body", ""});
      return;
    }
    const sim::Pose2& p = bodies[it->second].pose;
    const struct {
      const char* name;
      double want, got, diff;
      const char* unit;
    } q[] = {{"x", row.x, p.x, p.x - row.x, "m"},
             {"y", row.y, p.y, p.y - row.y, "m"},
             {"heading", row.theta, p.theta, sim::WrapAngle(p.theta - row.theta), "rad"}};
    for (const auto& c : q) {
      const double excess = std::abs(c.diff) - tolerances_.pose;
      if (excess <= 0 || excess <= worst_excess) continue;
      worst_excess = excess;
      const std::string unit = std::string(" ") + c.unit;
      worst = Divergence{frame.time, row.id, c.name, Fixed(c.want) + unit, Fixed(c.got) + unit,
                         Short(tolerances_.pose) + unit};
    }
  }
  if (worst) Diverge(*worst);
}

std::optional<Divergence> ReferenceCheck::First(const Run& run) const {
  if (first_ || !run.Done()) return first_;
  const double end = run.Time();
  if (next_event_ < reference_.events.size()) {
    const ReferenceRun::Event& want = reference_.events[next_event_];
    return Divergence{want.time, EventBody(want.text), "event", want.text,
                      "none (the run ended at " + Fixed(end) + " s)", ""};
  }
  if (next_frame_ < reference_.frames.size()) {
    const ReferenceRun::Frame& frame = reference_.frames[next_frame_];
    return Divergence{frame.time, "", "end", "a frame at " + Fixed(frame.time) + " s",
                      "the run ended at " + Fixed(end) + " s", ""};
  }
  return std::nullopt;
}

std::vector<CriterionResult> ReferenceCheck::Criteria(const Run& run) const {
  const std::string text = "matches the reference run " + reference_.dir + " (poses within " +
                           Short(tolerances_.pose) + " m/rad, event times within " +
                           Short(tolerances_.time) + " s)";
  const std::optional<Divergence> d = First(run);
  const std::string measured =
      d ? "first divergence at " + DivergenceText(*d)
        : "no divergence in " + std::to_string(frames_compared_) + " frames and " +
              std::to_string(next_event_) + " events";
  return {CriterionResult{text, measured, !d.has_value(), mark_}};
}

std::unique_ptr<ReferenceCheck> ReferenceCheckOf(const std::string& scenario_path,
                                                 const allocation::Tree& entry, const Mark& mark) {
  const allocation::Tree& ref = entry.At("reference");
  const std::string dir = ResolveReferenceDir(scenario_path, ref.At("dir").AsString());
  ReferenceTolerances tol;
  tol.pose = ref.NumberOr("pose_tolerance", tol.pose);
  tol.time = ref.NumberOr("time_tolerance", tol.time);
  try {
    return std::make_unique<ReferenceCheck>(LoadReferenceRun(dir), tol, mark);
  } catch (const std::runtime_error& e) {
    throw LoadError(mark, "expect.reference.dir", "a run's output folder (trajectories.csv, events.jsonl)",
                    std::string("\"") + dir + "\": " + e.what());
  }
}

}  // namespace coalesce::live
