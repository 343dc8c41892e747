// The Python module `coalesce`: load a scenario, run or step it, read poses,
// readings, task records and the result; allocate on a problem file or dict
// with any registered method; register allocation methods and controllers
// written in Python. Everything goes through the run library (behaviors/live/run.h)
// and the loaders, so a Python run is the command's run and a bad file gives
// the command's file:line:col message.
//
// The GIL: released while C++ steps (Run.step, Run.run_to_end, allocate), so
// other Python threads progress; taken again whenever C++ calls back into
// Python (a Python method's round, a Python controller's update).
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "allocation/method.h"
#include "behaviors/live/params.h"
#include "behaviors/live/problem_loader.h"
#include "behaviors/live/run.h"
#include "sim/yaml_file.h"
#include "tools/python/convert.h"

namespace coalesce::python {
namespace {

#ifdef COALESCE_PYTHON_TESTING
}  // namespace
// tests/greedy_method.cc: the C++ twin of the test suite's Python method.
void RegisterGreedyForTests(const std::string& name);
namespace {
#endif

// A scenario loaded once; shared so a Run keeps it alive (live::Run holds a
// reference to it).
struct Scenario {
  std::shared_ptr<const live::LoadedScenario> loaded;
};

// Samples every `every`-th step's body poses into one growing buffer, so the
// trajectory reaches Python as one (samples, bodies, 3) array without a
// Python call per step.
class TrajectoryRecorder final : public live::RunObserver {
 public:
  explicit TrajectoryRecorder(int every) : every_(every) {}
  void OnStep(const live::Run& run) override {
    if (run.StepIndex() % every_ != 0) return;
    const std::vector<sim::BodyState>& bodies = run.World().Bodies();
    bodies_ = static_cast<int>(bodies.size());
    times_.push_back(run.Time());
    for (const sim::BodyState& b : bodies) {
      poses_.push_back(b.pose.x);
      poses_.push_back(b.pose.y);
      poses_.push_back(b.pose.theta);
    }
  }
  py::array_t<double> Poses() const {
    py::array_t<double> a({static_cast<py::ssize_t>(times_.size()), static_cast<py::ssize_t>(bodies_),
                           static_cast<py::ssize_t>(3)});
    std::copy(poses_.begin(), poses_.end(), a.mutable_data());
    return a;
  }
  py::array_t<double> Times() const {
    py::array_t<double> a(static_cast<py::ssize_t>(times_.size()));
    std::copy(times_.begin(), times_.end(), a.mutable_data());
    return a;
  }

 private:
  int every_;
  int bodies_ = 0;
  std::vector<double> times_;
  std::vector<double> poses_;
};

// A controller written in Python: an object with update(time, readings) (and
// optionally reset()), or a plain callable (time, readings) -> (left, right).
class PyController final : public behaviors::Controller {
 public:
  explicit PyController(py::object impl) : impl_(std::move(impl)) {
    update_ = py::hasattr(impl_, "update") ? impl_.attr("update") : impl_;
  }
  ~PyController() override {
    // The run may be destroyed with the GIL released (never by this module,
    // but a C++ owner could): drop the references under it.
    py::gil_scoped_acquire gil;
    update_ = py::object();
    impl_ = py::object();
  }
  behaviors::WheelCommand Update(double time, const sim::RobotReadings& readings) override {
    py::gil_scoped_acquire gil;
    const py::object out = update_(time, ReadingsToPython(readings));
    const auto pair = out.cast<std::pair<double, double>>();
    return {pair.first, pair.second};
  }
  void Reset() override {
    py::gil_scoped_acquire gil;
    if (py::hasattr(impl_, "reset")) impl_.attr("reset")();
  }

 private:
  py::object impl_;
  py::object update_;
};

// An allocation method written in Python: fn(problem, params) -> assignments
// (convert.h for both shapes). The live loop calls it at every round, from
// inside Run.step with the GIL released, so it takes the GIL here.
class PyMethod final : public allocation::Method {
 public:
  PyMethod(std::string name, const py::object* fn) : name_(std::move(name)), fn_(fn) {}
  allocation::Result Allocate(const allocation::Problem& problem,
                              const allocation::Tree& params) const override {
    py::gil_scoped_acquire gil;
    const py::object answer = (*fn_)(ProblemToPython(problem), FromTree(params));
    return ToAllocationResult(answer, problem, name_);
  }

 private:
  std::string name_;
  const py::object* fn_;
};

void RegisterMethod(const std::string& name, const std::string& help, py::function fn) {
  if (allocation::Registry::Global().Find(name) != nullptr) {
    throw py::value_error("register_method: a method called '" + name + "' is registered already");
  }
  // The registry is process-wide and outlives the interpreter (it is
  // destroyed at exit, after Python finalizes), so the function is kept by a
  // reference that is never released rather than one whose release would run
  // without an interpreter.
  const py::object* kept = new py::object(std::move(fn));
  allocation::MethodInfo info;
  info.name = name;
  info.help = help;
  info.make = [name, kept]() { return std::make_unique<PyMethod>(name, kept); };
  allocation::Registry::Global().Register(std::move(info));
}

class PyRun {
 public:
  PyRun(const Scenario& scenario, std::optional<std::uint64_t> seed, std::optional<double> duration,
        const std::string& method, const py::object& params, const py::object& controller,
        int record_every)
      : scenario_(scenario.loaded) {
    live::RunOptions options;
    options.seed = seed;
    options.duration = duration;
    options.method = method;
    if (!params.is_none()) options.params = ToTree(params, "params");
    if (!controller.is_none()) {
      // Called here, with the GIL held: the factory answers per robot id.
      options.controller = [&controller](const live::Scenario& s,
                                         int robot) -> std::unique_ptr<behaviors::Controller> {
        const py::object made = controller(s.world.robots[robot].id, robot);
        if (made.is_none()) return nullptr;
        return std::make_unique<PyController>(made);
      };
    }
    run_ = std::make_unique<live::Run>(*scenario_, std::move(options));
    if (record_every < 0) throw py::value_error("record_every: expected >= 0, got " + std::to_string(record_every));
    if (record_every > 0) {
      recorder_ = std::make_unique<TrajectoryRecorder>(record_every);
      run_->AddObserver(recorder_.get());
    }
  }

  void Step(int n) {
    py::gil_scoped_release release;
    for (int i = 0; i < n && !run_->Done(); ++i) run_->Step();
  }
  py::dict RunToEnd() {
    live::RunResult r;
    {
      py::gil_scoped_release release;
      r = run_->RunToEnd();
    }
    return RunResultToPython(r);
  }
  py::dict Finish() {
    live::RunResult r;
    {
      py::gil_scoped_release release;
      r = run_->Finish();
    }
    return RunResultToPython(r);
  }
  py::dict Result() const { return RunResultToPython(run_->Result()); }

  // Body poses (x, y, theta) in World::Bodies() order: walls, obstacles,
  // objects, robots (see body_ids).
  py::array_t<double> Poses() const {
    const std::vector<sim::BodyState>& bodies = run_->World().Bodies();
    py::array_t<double> a({static_cast<py::ssize_t>(bodies.size()), static_cast<py::ssize_t>(3)});
    auto m = a.mutable_unchecked<2>();
    for (size_t i = 0; i < bodies.size(); ++i) {
      m(i, 0) = bodies[i].pose.x;
      m(i, 1) = bodies[i].pose.y;
      m(i, 2) = bodies[i].pose.theta;
    }
    return a;
  }
  py::array_t<double> RobotPoses() const {
    const std::vector<sim::BodyState>& bodies = run_->World().Bodies();
    const std::vector<int> index = RobotBodies();
    py::array_t<double> a({static_cast<py::ssize_t>(index.size()), static_cast<py::ssize_t>(3)});
    auto m = a.mutable_unchecked<2>();
    for (size_t i = 0; i < index.size(); ++i) {
      m(i, 0) = bodies[index[i]].pose.x;
      m(i, 1) = bodies[index[i]].pose.y;
      m(i, 2) = bodies[index[i]].pose.theta;
    }
    return a;
  }
  std::vector<std::string> BodyIds() const {
    std::vector<std::string> ids;
    for (const sim::BodyState& b : run_->World().Bodies()) ids.push_back(b.id);
    return ids;
  }
  std::vector<std::string> RobotIds() const {
    std::vector<std::string> ids;
    for (const sim::RobotDef& r : run_->Settings().world.robots) ids.push_back(r.id);
    return ids;
  }
  std::vector<int> RobotBodies() const {
    std::vector<int> out;
    for (int r = 0; r < static_cast<int>(run_->Settings().world.robots.size()); ++r) {
      out.push_back(run_->World().RobotBody(r));
    }
    return out;
  }
  int RobotIndex(const py::object& robot) const {
    const auto& robots = run_->Settings().world.robots;
    if (py::isinstance<py::str>(robot)) {
      const std::string id = robot.cast<std::string>();
      for (size_t r = 0; r < robots.size(); ++r) {
        if (robots[r].id == id) return static_cast<int>(r);
      }
      throw py::key_error("no robot '" + id + "'");
    }
    const int r = robot.cast<int>();
    if (r < 0 || r >= static_cast<int>(robots.size())) throw py::index_error("robot index out of range");
    return r;
  }
  py::dict Readings(const py::object& robot) const {
    return ReadingsToPython(run_->Sensors().Readings(RobotIndex(robot)));
  }
  py::list Tasks() const {
    py::list out;
    if (run_->Tasks() == nullptr) return out;
    for (const behaviors::TaskRecord& t : run_->Tasks()->Records()) out.append(TaskRecordToPython(t));
    return out;
  }
  py::array_t<double> Trajectory() const {
    if (!recorder_) throw py::value_error("trajectory: construct the Run with record_every=N (N >= 1)");
    return recorder_->Poses();
  }
  py::array_t<double> TrajectoryTimes() const {
    if (!recorder_) throw py::value_error("trajectory_times: construct the Run with record_every=N (N >= 1)");
    return recorder_->Times();
  }
  const live::Run& run() const { return *run_; }

 private:
  std::shared_ptr<const live::LoadedScenario> scenario_;  // before run_: outlives it
  std::unique_ptr<TrajectoryRecorder> recorder_;
  std::unique_ptr<live::Run> run_;
};

Scenario Load(const std::string& path) {
  auto loaded = std::make_shared<live::LoadedScenario>(live::LoadRunScenario(path));
  return Scenario{std::move(loaded)};
}

// `coalesce allocate` from Python: the problem from a file or a dict (as JSON
// text through the same strict loader, so a dict's mistakes get the loader's
// messages, positioned in that text), the file's method and params unless
// `method` is given; `params` set over them.
py::dict Allocate(const py::object& problem, const std::string& method, const py::object& params,
                  bool trace) {
  live::ProblemFile pf;
  if (py::isinstance<py::dict>(problem)) {
    const std::string text =
        py::module_::import("json").attr("dumps")(problem, py::arg("indent") = 2).cast<std::string>();
    pf = live::ParseProblemText(text, "<dict>");
  } else {
    pf = live::LoadProblemFile(py::str(py::module_::import("os").attr("fspath")(problem)).cast<std::string>());
  }
  if (pf.is_explicit) {
    throw py::value_error("allocate: the explicit form (values per coalition) is solved by `coalesce allocate`, not from Python");
  }
  const std::string name = method.empty() ? pf.method : method;
  if (name.empty()) throw pf.doc->ErrorAt("allocation.method", "a method name (or method=...)", "nothing");
  live::CheckMethodName(name);
  allocation::Tree merged = name == pf.method ? pf.params : allocation::Tree();
  if (!params.is_none()) {
    const allocation::Tree over = ToTree(params, "params");
    if (!merged.is_map()) merged = allocation::Tree::Map("allocation.params");
    for (const auto& [k, v] : over.AsMap()) merged.Set(k, v);
  }
  allocation::Result result;
  double total = 0;
  {
    py::gil_scoped_release release;
    try {
      result = allocation::RunMethod(name, pf.problem, merged);
    } catch (const allocation::InputError& e) {
      // As the command reports it: at the file's key when the path names one.
      if (e.path().empty() || e.path().rfind("params", 0) == 0 || e.path().rfind(name, 0) == 0) throw;
      throw pf.doc->ErrorAt(e.path(), e.expected(), e.got());
    }
    total = allocation::TotalValue(pf.problem, result);
  }
  return AllocationToPython(pf.problem, result, total, trace);
}

}  // namespace

PYBIND11_MODULE(coalesce, m) {
  m.doc() = "Coalesce: heterogeneous robot coalitions in physics, from Python";

  // Bad input: the loader's "file:line:col: key: expected X, got Y" line,
  // with its parts as attributes. A ValueError, as Python's own parsers raise.
  static py::exception<sim::LoadError> load_error(m, "LoadError", PyExc_ValueError);
  static py::exception<live::RunError> run_error(m, "RunError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const sim::LoadError& e) {
      py::object err = py::reinterpret_borrow<py::object>(load_error.ptr())(e.what());
      err.attr("file") = e.mark().file;
      err.attr("line") = e.mark().line;
      err.attr("col") = e.mark().col;
      err.attr("key") = e.path();
      err.attr("expected") = e.expected();
      err.attr("got") = e.got();
      PyErr_SetObject(load_error.ptr(), err.ptr());
    } catch (const live::RunError& e) {
      PyErr_SetString(run_error.ptr(), e.what());
    } catch (const allocation::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const live::UsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<Scenario>(m, "Scenario", "A scenario file read and checked once (coalesce.load)")
      .def_property_readonly("path", [](const Scenario& s) { return s.loaded->scenario.path; })
      .def_property_readonly("name", [](const Scenario& s) { return s.loaded->scenario.name; })
      .def_property_readonly("seed", [](const Scenario& s) { return s.loaded->scenario.seed; })
      .def_property_readonly("duration", [](const Scenario& s) { return s.loaded->scenario.duration; })
      .def_property_readonly("time_step",
                             [](const Scenario& s) { return s.loaded->scenario.world.physics.time_step; })
      .def_property_readonly("method",
                             [](const Scenario& s) { return s.loaded->problem ? s.loaded->problem->method : ""; })
      .def_property_readonly("robots",
                             [](const Scenario& s) {
                               std::vector<std::string> ids;
                               for (const auto& r : s.loaded->scenario.world.robots) ids.push_back(r.id);
                               return ids;
                             })
      .def_property_readonly("tasks",
                             [](const Scenario& s) {
                               std::vector<std::string> ids;
                               for (const auto& t : s.loaded->scenario.tasks) ids.push_back(t.id);
                               return ids;
                             })
      .def("problem",
           [](const Scenario& s) -> py::object {
             if (!s.loaded->problem) return py::none();
             return ProblemToPython(s.loaded->problem->problem);
           },
           "The scenario's allocation problem as a Python method receives it (None without tasks)")
      .def("__repr__", [](const Scenario& s) { return "<coalesce.Scenario " + s.loaded->scenario.path + ">"; });

  m.def("load", &Load, py::arg("path"),
        "Reads and checks a scenario file; bad input raises coalesce.LoadError (file:line:col)");

  py::class_<PyRun>(m, "Run", "A run of a scenario, stepped or run to the end (behaviors/live/run.h)")
      .def(py::init<const Scenario&, std::optional<std::uint64_t>, std::optional<double>, const std::string&,
                    const py::object&, const py::object&, int>(),
           py::arg("scenario"), py::kw_only(), py::arg("seed") = py::none(), py::arg("duration") = py::none(),
           py::arg("method") = "", py::arg("params") = py::none(), py::arg("controller") = py::none(),
           py::arg("record_every") = 0,
           "seed, duration [s], method (a registered name) and params (merged over the file's) override the "
           "file. controller: factory(robot_id, robot_index) -> None (the file's controller) or a controller "
           "(update(time, readings) -> (left, right) [m/s], or a callable) for that robot while it serves no "
           "task. record_every=N samples every N-th step's poses into Run.trajectory.")
      .def("step", &PyRun::Step, py::arg("n") = 1, "Takes n physics steps (fewer at the end)")
      .def("run_to_end", &PyRun::RunToEnd, "Steps to the end in C++ and returns the result")
      .def("finish", &PyRun::Finish, "Evaluates the expectations once and returns the result")
      .def("result", &PyRun::Result, "The result so far")
      .def_property_readonly("done", [](const PyRun& r) { return r.run().Done(); })
      .def_property_readonly("time", [](const PyRun& r) { return r.run().Time(); }, "simulated s")
      .def_property_readonly("end_time", [](const PyRun& r) { return r.run().EndTime(); })
      .def_property_readonly("step_index", [](const PyRun& r) { return r.run().StepIndex(); })
      .def_property_readonly("method", [](const PyRun& r) { return r.run().Method(); })
      .def_property_readonly("body_ids", &PyRun::BodyIds)
      .def_property_readonly("robot_ids", &PyRun::RobotIds)
      .def_property_readonly("robot_bodies", &PyRun::RobotBodies, "robot index -> row of poses()")
      .def("poses", &PyRun::Poses, "(bodies, 3) array of x [m], y [m], theta [rad], body_ids order")
      .def("robot_poses", &PyRun::RobotPoses, "(robots, 3) array, robot_ids order")
      .def("readings", &PyRun::Readings, py::arg("robot"), "A robot's sensor readings (id or index)")
      .def("tasks", &PyRun::Tasks, "Task records now (state, coalition, times, measured)")
      .def_property_readonly("trajectory", &PyRun::Trajectory, "(samples, bodies, 3) array (record_every)")
      .def_property_readonly("trajectory_times", &PyRun::TrajectoryTimes, "(samples,) simulated s");

  m.def("run",
        [](const std::string& path, std::optional<std::uint64_t> seed, std::optional<double> duration,
           const std::string& method, const py::object& params) {
          PyRun run(Load(path), seed, duration, method, params, py::none(), 0);
          return run.RunToEnd();
        },
        py::arg("path"), py::kw_only(), py::arg("seed") = py::none(), py::arg("duration") = py::none(),
        py::arg("method") = "", py::arg("params") = py::none(), "Loads and runs a scenario to the end");

  m.def("allocate", &Allocate, py::arg("problem"), py::arg("method") = "", py::arg("params") = py::none(),
        py::kw_only(), py::arg("trace") = false,
        "Forms coalitions for a problem file (path) or dict with a registered method; the result has the "
        "layout of `coalesce allocate --json`");
  m.def("register_method", &RegisterMethod, py::arg("name"), py::arg("help"), py::arg("fn"),
        "Registers fn(problem: dict, params) -> [{task, robots, ...}] as allocation method `name`");
  m.def("methods",
        []() {
          std::vector<std::pair<std::string, std::string>> out;
          for (const allocation::MethodInfo* i : allocation::Registry::Global().List()) {
            out.emplace_back(i->name, i->help);
          }
          return out;
        },
        "The registered methods as (name, help)");
#ifdef COALESCE_PYTHON_TESTING
  m.def("_register_cpp_greedy", &RegisterGreedyForTests, py::arg("name"),
        "Test helper: registers the C++ greedy method of tools/python/tests");
#endif
}

}  // namespace coalesce::python
