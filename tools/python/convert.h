// Conversions between Coalesce's C++ values and Python objects for the
// `coalesce` module: problems, readings, task records and results become
// dicts, lists and NumPy arrays; parameters and a Python method's answer come
// back as allocation::Tree and allocation::Result. The GIL must be held.
#ifndef COALESCE_TOOLS_PYTHON_CONVERT_H_
#define COALESCE_TOOLS_PYTHON_CONVERT_H_

#include <pybind11/pybind11.h>

#include <string>

#include "allocation/model.h"
#include "allocation/tree.h"
#include "behaviors/live/run.h"
#include "behaviors/task_manager.h"
#include "sim/sensor_readings.h"

namespace coalesce::python {

namespace py = pybind11;

// None, bool, numbers, strings, lists/tuples and dicts with string keys;
// anything else throws allocation::InputError at `path`.
allocation::Tree ToTree(py::handle value, const std::string& path);
py::object FromTree(const allocation::Tree& tree);

// The problem as a Python method sees it: {name, time, dimensions, robots:
// [{id, type, devices: [{kind, name, attributes}], resources, group, busy,
// pose: (x, y, theta) | None}], tasks: [{id, type, value, priority, arrival,
// place, needs: [{slot, kind, count, min, weight}], constraints: [{kind,
// slots}], max_size, params}]}. Robots and tasks are in problem order, so a
// list index is the index the method may answer with.
py::dict ProblemToPython(const allocation::Problem& problem);

// A Python method's answer: a list of assignments, each a dict {task, robots,
// score?, score_name?, leader?, slots?, details?} (task and robots as ids or
// indices) or a pair (task, robots). Throws allocation::InputError naming the
// bad entry ("<method>[i].robots") so a wrong answer is an error, not a
// silently dropped coalition.
allocation::Result ToAllocationResult(py::handle answer, const allocation::Problem& problem,
                                      const std::string& method);

// The layout of `coalesce allocate --json` (robots and tasks by id), so a
// Python result compares with the command's output key by key.
py::dict AllocationToPython(const allocation::Problem& problem, const allocation::Result& result,
                            double total_value, bool trace);

// One robot's readings: {robot, robot_id, devices: [{name, kind, enabled,
// valid, stamp, updates, and by kind: bumper {contact, front, back, left,
// right, contacts}, fiducial {detections}, camera {blobs}, laser/sonar
// {max_range, bearings, ranges, hit_body} (NumPy arrays), gps/odometry
// {pose}}]}. Angles in rad, lengths in m, frames as in sim/sensor_readings.h.
py::dict ReadingsToPython(const sim::RobotReadings& readings);

py::dict TaskRecordToPython(const behaviors::TaskRecord& record);
py::dict RunResultToPython(const live::RunResult& result);

}  // namespace coalesce::python

#endif  // COALESCE_TOOLS_PYTHON_CONVERT_H_
