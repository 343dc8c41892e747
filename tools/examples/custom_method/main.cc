// A user's program against the installed Coalesce package: it registers an
// allocation method of its own ("nearest": each task, in file order, gets
// the nearest idle robot that can serve it alone, extensions.h), runs a
// scenario with it in physics and prints what happened. Exit 0 when the
// scenario's expectations pass.
#include <iostream>

#include "behaviors/live/run.h"
#include "extensions.h"

int main(int argc, char** argv) {
  using namespace coalesce;
  if (argc != 2) {
    std::cerr << "usage: custom_method SCENARIO\n";
    return 2;
  }
  custom_method::RegisterExtensions();
  try {
    const live::LoadedScenario scenario = live::LoadRunScenario(argv[1]);
    live::RunOptions options;
    options.method = "nearest";
    live::Run run(scenario, options);
    const live::RunResult result = run.RunToEnd();
    for (const auto& t : result.tasks) {
      std::cout << t.id << ": " << behaviors::TaskStateName(t.state) << " by";
      for (const auto& id : t.coalition) std::cout << " " << id;
      std::cout << "\n";
    }
    for (const auto& c : result.criteria) {
      std::cout << (c.passed ? "PASS " : "FAIL ") << c.text << " (measured " << c.measured << ")\n";
    }
    return result.passed ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
