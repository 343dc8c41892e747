// The plan: the experiment's cells (scenario x method x params x faults)
// times its seeds, each run an ordinary `coalesce run` command line, with a
// derived scenario file where the run needs one.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "behaviors/live/scenario_file.h"
#include "sim/rng.h"
#include "tools/sweep/sweep.h"

namespace coalesce::sweep {
namespace {

namespace fs = std::filesystem;

struct Team {
  std::vector<std::string> ids;                  // robots with devices: the team
  std::map<std::string, std::vector<std::string>> kinds;  // id -> device kinds
  std::set<std::string> stopped;                 // robots the file itself stops
  double duration = 0;
};

Team ReadTeam(const live::Scenario& s) {
  Team t;
  t.duration = s.duration;
  for (const sim::RobotDef& r : s.world.robots) {
    const sim::RobotTypeDef& type = s.world.robot_types.at(r.type);
    // A robot without devices (an intruder) is scenery, not a team member:
    // the sweep never injects its faults.
    if (type.devices.empty()) continue;
    t.ids.push_back(r.id);
    for (const sim::DeviceDef& d : type.devices) t.kinds[r.id].push_back(d.kind);
  }
  for (const live::FaultSpec& f : s.faults) {
    if (f.stop) t.stopped.insert(s.world.robots[f.robot].id);
  }
  return t;
}

// The faults of one run: each team robot's drive (device) fails with the
// setting's probability, at a time uniform in its window, from the stream
// (seed, "sweep/drive/" + id): a seed draws the same faults for every method.
YAML::Node DrawFaults(const FaultSetting& f, const Team& team, std::uint64_t seed) {
  YAML::Node list(YAML::NodeType::Sequence);
  auto at = [](sim::Rng& rng, const FaultSetting& f) {
    // Millisecond instants: short in the derived file, exact in the CSV.
    return std::round(rng.Uniform(f.window_lo, f.window_hi) * 1000) / 1000;
  };
  for (const std::string& id : team.ids) {
    if (f.drive_p > 0 && !team.stopped.count(id)) {
      sim::Rng rng = sim::DeriveStream(seed, "sweep/drive/" + id);
      if (rng.Uniform() < f.drive_p) {
        YAML::Node e;
        e["at"] = at(rng, f);
        e["robot"] = id;
        e["stop"] = true;
        list.push_back(e);
      }
    }
    if (f.device_p > 0) {
      const auto& kinds = team.kinds.at(id);
      if (std::find(kinds.begin(), kinds.end(), f.device_kind) == kinds.end()) continue;
      sim::Rng rng = sim::DeriveStream(seed, "sweep/device/" + f.device_kind + "/" + id);
      if (rng.Uniform() < f.device_p) {
        YAML::Node e;
        e["at"] = at(rng, f);
        e["robot"] = id;
        e["device"] = f.device_kind + "#1";
        e["kill"] = true;
        list.push_back(e);
      }
    }
  }
  return list;
}

std::string Emit(const YAML::Node& node, const std::string& header) {
  YAML::Emitter out;
  out << node;
  return header + out.c_str() + "\n";
}

}  // namespace

Plan MakePlan(const Experiment& e, const std::string& out) {
  Plan plan;
  plan.experiment = e;
  plan.out = fs::absolute(out).lexically_normal().string();
  const std::string version = Version();
  std::map<std::string, Team> teams;  // by file: loaded once
  int cell = 0;
  std::uint64_t plan_hash = sim::Fnv1a64(version);
  for (const ScenarioEntry& sc : e.scenarios) {
    std::optional<live::Scenario> loaded;
    std::string file_text;
    if (!sc.file.empty()) {
      // Loaded once, here: a bad scenario is bad input of the sweep (exit 2),
      // not a column of failed runs.
      loaded = live::LoadScenario(sc.file);
      teams[sc.file] = ReadTeam(*loaded);
      file_text = ReadFile(sc.file);
    }
    for (const FaultSetting& fault : e.faults) {
      for (const MethodEntry& m : e.methods) {
        std::string params;
        for (const auto& [k, v] : m.params) params += (params.empty() ? "" : ";") + k + "=" + v;
        const std::string label = sc.label + " | " + m.name + (params.empty() ? "" : " " + params) +
                                  " | " + fault.name;
        for (std::uint64_t seed : sc.seeds.empty() ? e.seeds : sc.seeds) {
          RunSpec r;
          r.index = static_cast<int>(plan.runs.size());
          r.cell = cell;
          r.cell_label = label;
          r.scenario = sc.label;
          r.method = m.name;
          r.params = params;
          r.seed = seed;
          r.faults = fault.name;
          char id[64];
          std::snprintf(id, sizeof id, "c%03d-s%llu", cell, static_cast<unsigned long long>(seed));
          r.id = id;
          // The scenario the run reads: the file itself when nothing is
          // changed, else a derived copy (the world path made absolute, the
          // duration, the drawn faults).
          YAML::Node doc;
          Team team;
          const std::string derived_file = plan.out + "/scenarios/" + r.id + ".yaml";
          if (sc.generate) {
            const std::string text = GenerateScenario(*sc.generate, seed, *e.duration, sc.label);
            team = ReadTeam(live::ParseScenario(text, derived_file));
            doc = YAML::Load(text);
          } else {
            team = teams[sc.file];
          }
          const double duration = e.duration.value_or(team.duration);
          if (fault.Any() && fault.window_hi >= duration) {
            throw sim::LoadError(sim::Mark{e.file, 0, 0}, "faults",
                                 "fault windows ending before " + sc.label + "'s duration (" +
                                     FormatDouble(duration) + " s)",
                                 "a window to " + FormatDouble(fault.window_hi) + " s");
          }
          const bool derive = sc.generate || e.duration || fault.Any();
          if (derive && !sc.generate) {
            doc = YAML::Load(file_text);
            if (doc["world"] && doc["world"].IsScalar()) {
              doc["world"] = live::ResolveInclude(sc.file, doc["world"].Scalar());
            }
            if (e.duration) doc["duration"] = *e.duration;
          }
          if (fault.Any()) {
            YAML::Node faults = doc["faults"] ? doc["faults"] : YAML::Node(YAML::NodeType::Sequence);
            for (const YAML::Node& f : DrawFaults(fault, team, seed)) faults.push_back(f);
            doc["faults"] = faults;
          }
          r.team_size = static_cast<int>(team.ids.size());
          if (derive) {
            r.scenario_file = derived_file;
            r.derived_text = Emit(doc, "# Derived by coalesce sweep (" + e.name + ", run " + r.id +
                                           ") from " + (sc.generate ? "the generator" : sc.file) + "\n");
          } else {
            r.scenario_file = sc.file;
          }
          r.args = {"run", r.scenario_file, "--seed", std::to_string(seed), "--quiet", "--no-video",
                    "--method", m.name};
          if (e.optimal_per_round) r.args.push_back("--reference-optimal");
          for (const auto& [k, v] : m.params) {
            r.args.push_back("--param");
            r.args.push_back(k + "=" + v);
          }
          std::string key = version;
          for (const std::string& a : r.args) key += "\n" + a;
          key += "\n" + (derive ? r.derived_text : file_text);
          r.hash = Hex64(sim::Fnv1a64(key));
          plan_hash = sim::Fnv1a64(Hex64(plan_hash) + r.hash);
          plan.runs.push_back(std::move(r));
        }
        ++cell;
      }
    }
  }
  plan.hash = Hex64(plan_hash);
  return plan;
}

std::string RunDir(const Plan& plan, const RunSpec& run) { return plan.out + "/runs/" + run.id; }
std::string StatusFile(const Plan& plan, const RunSpec& run) {
  return plan.out + "/status/" + run.id + ".json";
}
std::string LogFile(const Plan& plan, const RunSpec& run) { return plan.out + "/logs/" + run.id + ".log"; }

std::string CommandLine(const std::string& coalesce, const Plan& plan, const RunSpec& run) {
  std::string line = ShellQuote(coalesce);
  for (const std::string& a : run.args) line += " " + ShellQuote(a);
  return line + " --out " + ShellQuote(RunDir(plan, run));
}

namespace {
constexpr char kPlanHeader[] = "# coalesce sweep plan v1";
}  // namespace

void WritePlanFiles(const Plan& plan, const std::vector<int>& which) {
  fs::create_directories(plan.out);
  std::ostringstream tsv;
  // Tab-separated: no field holds a tab (ids, labels, paths and params are
  // checked names), and the args close each line.
  tsv << kPlanHeader << "\n";
  tsv << "experiment\t" << plan.experiment.name << "\t" << plan.hash << "\t"
      << fs::absolute(plan.experiment.file).string() << "\t";
  for (size_t i = 0; i < plan.experiment.measures.size(); ++i) {
    tsv << (i ? "," : "") << plan.experiment.measures[i];
  }
  tsv << "\n";
  for (const RunSpec& r : plan.runs) {
    tsv << "run\t" << r.index << "\t" << r.id << "\t" << r.cell << "\t" << r.cell_label << "\t"
        << r.scenario << "\t" << r.team_size << "\t" << r.method << "\t" << r.params << "\t" << r.seed
        << "\t" << r.faults << "\t" << r.scenario_file << "\t" << r.hash;
    for (const std::string& a : r.args) tsv << "\t" << a;
    tsv << "\n";
  }
  WriteFileAtomic(plan.out + "/plan.tsv", tsv.str());
  WriteFileAtomic(plan.out + "/experiment.yaml", plan.experiment.text);
  auto write = [&](const RunSpec& r) {
    if (!r.derived_text.empty()) WriteFileAtomic(r.scenario_file, r.derived_text);
  };
  if (which.empty()) {
    for (const RunSpec& r : plan.runs) write(r);
  } else {
    for (int i : which) write(plan.runs[i]);
  }
}

Plan ReadPlan(const std::string& out) {
  Plan plan;
  plan.out = fs::absolute(out).lexically_normal().string();
  std::istringstream in(ReadFile(plan.out + "/plan.tsv"));
  std::string line;
  std::getline(in, line);
  if (line != kPlanHeader) throw std::runtime_error(plan.out + "/plan.tsv: not a sweep plan");
  auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::stringstream ss(l);
    for (std::string x; std::getline(ss, x, '\t');) f.push_back(x);
    return f;
  };
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split(line);
    if (f.size() >= 5 && f[0] == "experiment") {
      plan.experiment.name = f[1];
      plan.hash = f[2];
      plan.experiment.file = f[3];
      std::stringstream ms(f[4]);
      for (std::string m; std::getline(ms, m, ',');) plan.experiment.measures.push_back(m);
    } else if (f.size() >= 13 && f[0] == "run") {
      RunSpec r;
      r.index = std::stoi(f[1]);
      r.id = f[2];
      r.cell = std::stoi(f[3]);
      r.cell_label = f[4];
      r.scenario = f[5];
      r.team_size = std::stoi(f[6]);
      r.method = f[7];
      r.params = f[8];
      r.seed = std::stoull(f[9]);
      r.faults = f[10];
      r.scenario_file = f[11];
      r.hash = f[12];
      r.args.assign(f.begin() + 13, f.end());
      plan.runs.push_back(std::move(r));
    } else {
      throw std::runtime_error(plan.out + "/plan.tsv: a malformed line: " + line);
    }
  }
  if (fs::exists(plan.out + "/experiment.yaml")) plan.experiment.text = ReadFile(plan.out + "/experiment.yaml");
  return plan;
}

}  // namespace coalesce::sweep
