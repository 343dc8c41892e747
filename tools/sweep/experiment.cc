// Reads an experiment file (README.md beside this file) strictly: unknown
// keys, wrong types, unknown methods or parameters and empty grids are
// errors with file:line:col, raised before anything is written.
#include <cmath>
#include <filesystem>
#include <set>

#include "allocation/method.h"
#include "behaviors/live/method_params.h"
#include "behaviors/live/scenario_file.h"
#include "tools/sweep/sweep.h"

namespace coalesce::sweep {
namespace {

using sim::Node;

// Limits that keep a few lines of grid from expanding past memory: ten
// axes of ten values are 1e10 cells. A real grid is a few dozen cells; a
// sweep of a million runs is weeks of cluster time.
constexpr long long kMaxGridCells = 1000;
constexpr long long kMaxRuns = 1000000;

// A parameter grid: nested maps flatten into dotted keys; a list is one
// axis of the grid (no method parameter takes a list).
void FlattenParams(const Node& n, const std::string& prefix,
                   std::vector<std::pair<std::string, std::vector<Node>>>& axes) {
  for (const auto& [k, v] : n.Entries()) {
    const std::string key = prefix.empty() ? k : prefix + "." + k;
    if (v.IsMap()) {
      FlattenParams(v, key, axes);
    } else if (v.IsList()) {
      if (v.Items().empty()) v.Fail("at least one value");
      axes.push_back({key, v.Items()});
    } else {
      axes.push_back({key, {v}});
    }
  }
}

std::vector<MethodEntry> ReadMethod(const Node& n) {
  std::string name;
  std::optional<Node> params;
  if (n.IsScalar()) {
    name = n.String();
  } else {
    n.CheckKeys({"name", "params"});
    name = n.Get("name").String();
    params = n.Find("params");
  }
  const Node& name_node = n.IsScalar() ? n : n.Get("name");
  const allocation::MethodInfo* info = allocation::Registry::Global().Find(name);
  if (info == nullptr) name_node.Fail("one of {" + live::MethodNames() + "}");
  std::vector<std::pair<std::string, std::vector<Node>>> axes;
  if (params) {
    if (!params->IsMap()) params->Fail("a map of parameter: value or [values...]");
    FlattenParams(*params, "", axes);
  }
  // Every value is checked against the method's declared parameter, at its
  // own position in the file.
  for (const auto& [key, values] : axes) {
    for (const Node& v : values) {
      if (!v.IsScalar()) v.Fail("a scalar parameter value");
      if (auto bad = live::CheckParam(*info, key, v.ToTree())) v.Fail(bad->expected, bad->got);
    }
  }
  double cells = 1;  // a double: the product of many axes overflows an integer
  for (const auto& axis : axes) cells *= static_cast<double>(axis.second.size());
  if (cells > kMaxGridCells) {
    params->Fail("a grid of at most " + std::to_string(kMaxGridCells) + " cells",
                 FormatDouble(cells) + " cells");
  }
  std::vector<MethodEntry> out = {MethodEntry{name, {}}};
  for (const auto& [key, values] : axes) {
    std::vector<MethodEntry> next;
    for (const MethodEntry& m : out) {
      for (const Node& v : values) {
        MethodEntry e = m;
        e.params.push_back({key, v.Scalar()});
        next.push_back(std::move(e));
      }
    }
    out = std::move(next);
  }
  return out;
}

GeneratorSpec ReadGenerator(const Node& n, std::vector<int>& sizes) {
  n.CheckKeys({"robots", "mix", "box_push_per_robot", "navigate_per_robot", "obstacle_density",
               "traps", "cell"});
  GeneratorSpec g;
  const Node robots = n.Get("robots");
  if (robots.IsList()) {
    if (robots.Items().empty()) robots.Fail("at least one team size");
    for (const Node& r : robots.Items()) sizes.push_back(static_cast<int>(r.Int(1, 5000)));
  } else {
    sizes.push_back(static_cast<int>(robots.Int(1, 5000)));
  }
  if (auto mix = n.Find("mix")) {
    if (!mix->IsMap()) mix->Fail("a map of robot type (laser, camera, bumper) to fraction");
    g.mix.clear();
    double total = 0;
    for (const auto& [k, v] : mix->Entries()) {
      if (k != "laser" && k != "camera" && k != "bumper") {
        mix->Get(k).Fail("a fraction of laser, camera or bumper robots", "the type \"" + k + "\"");
      }
      // Shares, normalised by their sum; bounded, because the generator's
      // count robots * share / sum overflows to inf at 1e308 (a hang).
      g.mix[k] = v.NumberIn(0, 1e6);
      total += g.mix[k];
    }
    if (total <= 0) mix->Fail("fractions with a positive sum");
  }
  if (auto v = n.Find("box_push_per_robot")) g.box_push_per_robot = v->NumberIn(0, 0.5);
  if (auto v = n.Find("navigate_per_robot")) g.navigate_per_robot = v->NumberIn(0, 1);
  if (auto v = n.Find("obstacle_density")) g.obstacle_density = v->NumberIn(0, 0.5);
  if (auto v = n.Find("traps")) g.traps = v->Bool();
  if (auto v = n.Find("cell")) g.cell = v->NumberIn(3, 20);
  return g;
}

FaultSetting ReadFault(const Node& n, double duration_hint) {
  FaultSetting f;
  if (n.IsScalar()) {
    if (n.String() != "none") n.Fail("none or a map {name, drive, device}");
    return f;
  }
  n.CheckKeys({"name", "drive", "device"});
  f.name = n.Get("name").String();
  auto window = [&](const Node& m) {
    const std::vector<double> w = m.Get("window").Numbers(2);
    if (w[0] < 0 || w[1] <= w[0]) m.Get("window").Fail("[from, to] with 0 <= from < to [s]");
    if (duration_hint > 0 && w[1] >= duration_hint) {
      m.Get("window").Fail("a window ending before the duration (" + FormatDouble(duration_hint) + " s)");
    }
    f.window_lo = w[0];
    f.window_hi = w[1];
  };
  if (auto d = n.Find("drive")) {
    d->CheckKeys({"p", "window"});
    f.drive_p = d->Get("p").NumberIn(0, 1);
    window(*d);
  }
  if (auto d = n.Find("device")) {
    d->CheckKeys({"kind", "p", "window"});
    f.device_kind = d->Get("kind").OneOf({"laser", "camera", "sonar", "fiducial", "gps", "comm", "bumper"});
    f.device_p = d->Get("p").NumberIn(0, 1);
    window(*d);
  }
  if (!n.Find("drive") && !n.Find("device")) n.Fail("a fault setting with drive: or device:");
  return f;
}

// `seeds:` as a list or {first, count}: at the top level, or on one
// scenario entry (its runs use these instead, e.g. fewer seeds for the
// largest generated teams).
std::vector<std::uint64_t> ReadSeeds(const Node& seeds) {
  std::vector<std::uint64_t> out;
  if (seeds.IsList()) {
    std::set<std::uint64_t> seen;
    for (const Node& s : seeds.Items()) {
      const auto v = static_cast<std::uint64_t>(s.Int(0, 1LL << 52));
      if (!seen.insert(v).second) s.Fail("distinct seeds", "seed " + std::to_string(v) + " again");
      out.push_back(v);
    }
    if (out.empty()) seeds.Fail("at least one seed");
  } else if (seeds.IsMap()) {
    seeds.CheckKeys({"first", "count"});
    const long long first = seeds.Find("first") ? seeds.Get("first").Int(0, 1LL << 52) : 1;
    const long long count = seeds.Get("count").Int(1, 100000);
    for (long long i = 0; i < count; ++i) out.push_back(static_cast<std::uint64_t>(first + i));
  } else {
    seeds.Fail("a list of seeds or {first, count}");
  }
  return out;
}

// The plan's size, (scenarios x seeds) x methods x faults, before MakePlan
// builds a command line for each run.
void CheckRunCount(const Experiment& e, const Node& seeds) {
  long long runs = 0;
  const long long cells = static_cast<long long>(e.methods.size() * e.faults.size());
  for (const ScenarioEntry& s : e.scenarios) {
    runs += cells * static_cast<long long>(s.seeds.empty() ? e.seeds.size() : s.seeds.size());
  }
  if (runs > kMaxRuns) {
    seeds.Fail("an experiment of at most " + std::to_string(kMaxRuns) +
                   " runs (scenarios x methods x faults x seeds)",
               std::to_string(runs) + " runs");
  }
}

}  // namespace

const std::vector<std::string>& MeasureNames() {
  static const std::vector<std::string> names = {"success", "completion_time", "makespan", "distance",
                                                 "allocation_time", "value", "messages", "round_optimum"};
  return names;
}

namespace {

Experiment ReadExperiment(const sim::Document& doc, const std::string& text, const std::string& file) {
  const Node root = doc.Root();
  if (!root.IsMap()) root.Fail("an experiment (a map with scenarios, methods, seeds)");
  root.CheckKeys({"name", "description", "scenarios", "methods", "seeds", "faults", "duration", "optimal_per_round",
                  "run_timeout", "measures"});
  Experiment e;
  e.file = file;
  e.text = text;
  e.name = std::filesystem::path(file).stem().string();
  if (auto n = root.Find("name")) e.name = n->String();
  if (auto d = root.Find("description")) d->String();
  if (auto d = root.Find("duration")) e.duration = d->PositiveNumber();
  if (auto t = root.Find("run_timeout")) e.run_timeout = t->PositiveNumber();
  if (auto o = root.Find("optimal_per_round")) e.optimal_per_round = o->Bool();

  const Node scenarios = root.Get("scenarios");
  if (!scenarios.IsList() || scenarios.Items().empty()) scenarios.Fail("a list of scenarios");
  std::set<std::string> labels;
  for (const Node& s : scenarios.Items()) {
    if (!s.IsMap()) s.Fail("{file: PATH} or {generate: {...}}");
    s.CheckKeys({"file", "generate", "name", "seeds"});
    std::vector<std::uint64_t> own_seeds;
    if (auto n = s.Find("seeds")) own_seeds = ReadSeeds(*n);
    if (s.Find("file") && s.Find("generate")) s.Fail("file: or generate:, not both");
    if (auto f = s.Find("file")) {
      ScenarioEntry entry;
      entry.file = live::ResolveInclude(file, f->String());
      if (entry.file.empty()) f->Fail("a scenario file (relative to the experiment or a folder above it)", "\"" + f->String() + "\", not found");
      entry.file = std::filesystem::weakly_canonical(entry.file).string();
      entry.label = s.Find("name") ? s.Get("name").String() : std::filesystem::path(entry.file).stem().string();
      if (!labels.insert(entry.label).second) s.Fail("a scenario name used once", "\"" + entry.label + "\" again");
      entry.seeds = own_seeds;
      e.scenarios.push_back(entry);
    } else if (auto g = s.Find("generate")) {
      if (!g->IsMap()) g->Fail("a map of generator settings");
      if (!e.duration) root.Fail("a duration: (generated scenarios have no duration of their own)", "none");
      std::vector<int> sizes;
      const GeneratorSpec spec = ReadGenerator(*g, sizes);
      const std::string base = s.Find("name") ? s.Get("name").String() : "generated";
      for (int size : sizes) {
        ScenarioEntry entry;
        entry.generate = spec;
        entry.generate->robots = size;
        entry.label = base + "_n" + std::to_string(size);
        entry.seeds = own_seeds;
        if (!labels.insert(entry.label).second) g->Get("robots").Fail("distinct team sizes", "\"" + entry.label + "\" again");
        e.scenarios.push_back(entry);
      }
    } else {
      s.Fail("{file: PATH} or {generate: {...}}");
    }
  }

  const Node methods = root.Get("methods");
  if (methods.IsScalar() && methods.String() == "all") {
    for (const allocation::MethodInfo* m : allocation::Registry::Global().List()) {
      e.methods.push_back(MethodEntry{m->name, {}});
    }
  } else {
    if (!methods.IsList() || methods.Items().empty()) methods.Fail("all, or a list of methods");
    for (const Node& m : methods.Items()) {
      for (MethodEntry& entry : ReadMethod(m)) e.methods.push_back(std::move(entry));
    }
  }

  e.seeds = ReadSeeds(root.Get("seeds"));

  e.faults.push_back(FaultSetting{});  // `none` when the key is absent
  if (auto faults = root.Find("faults")) {
    if (!faults->IsList() || faults->Items().empty()) faults->Fail("a list of fault settings");
    e.faults.clear();
    std::set<std::string> names;
    for (const Node& f : faults->Items()) {
      FaultSetting setting = ReadFault(f, e.duration.value_or(0));
      if (!names.insert(setting.name).second) f.Fail("a fault setting name used once", "\"" + setting.name + "\" again");
      e.faults.push_back(setting);
    }
  }

  CheckRunCount(e, root.Get("seeds"));
  e.measures = MeasureNames();
  if (auto m = root.Find("measures")) {
    e.measures.clear();
    for (const Node& item : m->Items()) e.measures.push_back(item.OneOf(MeasureNames()));
    if (e.measures.empty()) m->Fail("at least one measure");
  }
  return e;
}

}  // namespace

Experiment LoadExperiment(const std::string& file) {
  std::unique_ptr<sim::Document> doc = sim::Document::Load(file);
  return ReadExperiment(*doc, ReadFile(file), file);
}

Experiment ParseExperiment(const std::string& text, const std::string& file) {
  return ReadExperiment(*sim::Document::Parse(text, file), text, file);
}

}  // namespace coalesce::sweep
