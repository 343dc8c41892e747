// Regression against a committed reference run: a run's trajectories and
// events compared, as it goes, with those of an earlier run's output folder
// (its trajectories.csv and events.jsonl). The first divergence (when, which
// body, which quantity, the reference and actual values, the tolerance) is
// recorded and becomes a failed criterion of the run, so `coalesce run`
// exits 1 and summary.json and the JUnit report carry it.
//
// Two ways in: `coalesce run --compare-to DIR` (the command attaches a
// ReferenceCheck), or an `expect:` entry
//   - reference: {dir: ref/demo, pose_tolerance: 0.001, time_tolerance: 0.01}
// (dir relative to the scenario file), which the Run attaches itself, so
// every program that runs the scenario checks it.
#ifndef COALESCE_BEHAVIORS_LIVE_REFERENCE_H_
#define COALESCE_BEHAVIORS_LIVE_REFERENCE_H_

#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "allocation/tree.h"
#include "behaviors/live/run.h"

namespace coalesce::live {

// An output folder's trajectories and events, as written by RunOutput.
struct ReferenceRun {
  struct Row {
    std::string id;
    double x = 0, y = 0, theta = 0;  // world frame [m, rad]
  };
  struct Frame {
    double time = 0;  // s
    std::vector<Row> rows;
  };
  struct Event {
    double time = 0;   // s
    std::string text;  // the events.jsonl line without its "t" member
  };
  std::string dir;
  std::vector<Frame> frames;  // by time
  std::vector<Event> events;  // in file order
};

// Reads DIR/trajectories.csv and DIR/events.jsonl; std::runtime_error
// naming the file and line when either is missing or malformed.
ReferenceRun LoadReferenceRun(const std::string& dir);

// `dir` as written in `scenario_path`'s expect: entry: relative to the
// scenario file's folder unless absolute.
std::string ResolveReferenceDir(const std::string& scenario_path, const std::string& dir);

struct ReferenceTolerances {
  double pose = 1e-6;  // m for x and y, rad for heading
  double time = 1e-6;  // s, for event times
};

struct Divergence {
  double time = 0;        // s: the reference instant where it first differs
  std::string body;       // robot or object id ("" when an event names none)
  std::string quantity;   // x | y | heading | presence | event | event time | end
  std::string reference;  // the reference's value
  std::string actual;     // the run's value
  std::string tolerance;  // "1e-06 m"; "" for an exact comparison
};

// "t = 2.300 s, body a, x: reference 1.250000 m, actual 1.262417 m (tolerance 1e-06 m)".
std::string DivergenceText(const Divergence& d);

class ReferenceCheck : public RunObserver {
 public:
  // `mark` is where the comparison was asked for (the expect: entry, or
  // {"--compare-to", 0, 0}).
  ReferenceCheck(ReferenceRun reference, ReferenceTolerances tolerances, Mark mark);

  void OnStart(const Run& run) override;
  void OnEvent(const Run& run, const RunEvent& event) override;
  void OnStep(const Run& run) override;
  // One criterion: passed while nothing diverged (and, once the run is
  // done, when the reference has nothing left the run did not reach).
  std::vector<CriterionResult> Criteria(const Run& run) const override;

  // The first divergence so far, including the reference's unmatched tail
  // once the run is done.
  std::optional<Divergence> First(const Run& run) const;

 private:
  void ComparePoses(const ReferenceRun::Frame& frame, const Run& run);
  void Diverge(Divergence d);

  ReferenceRun reference_;
  ReferenceTolerances tolerances_;
  Mark mark_;
  std::map<std::string, std::size_t> body_of_;  // id -> index into World::Bodies()
  std::size_t next_frame_ = 0;
  std::size_t next_event_ = 0;
  std::size_t frames_compared_ = 0;
  std::optional<Divergence> first_;
};

// The ReferenceCheck of an expect: entry {reference: {dir, pose_tolerance,
// time_tolerance}} of the scenario at `scenario_path`. Throws LoadError at
// `mark` when the folder cannot be read.
std::unique_ptr<ReferenceCheck> ReferenceCheckOf(const std::string& scenario_path,
                                                 const allocation::Tree& entry, const Mark& mark);

}  // namespace coalesce::live

#endif  // COALESCE_BEHAVIORS_LIVE_REFERENCE_H_
