#include "tools/python/convert.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace coalesce::python {
namespace {

using allocation::InputError;
using allocation::Tree;

py::tuple PoseTuple(double x, double y, double theta) { return py::make_tuple(x, y, theta); }

py::dict Numbers(const std::map<std::string, double>& m) {
  py::dict d;
  for (const auto& [k, v] : m) d[py::str(k)] = v;
  return d;
}

py::array_t<double> DoubleArray(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::array_t<int> IntArray(const std::vector<int>& v) {
  py::array_t<int> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// A robot or task named by id (str) or index (int) in a Python answer.
int IndexOf(py::handle ref, int count, const std::function<int(const std::string&)>& by_id,
            const std::string& path, const std::string& what) {
  if (py::isinstance<py::str>(ref)) {
    const std::string id = ref.cast<std::string>();
    const int i = by_id(id);
    if (i < 0) throw InputError(path, "a " + what + " id of the problem", "\"" + id + "\"");
    return i;
  }
  if (py::isinstance<py::int_>(ref) && !py::isinstance<py::bool_>(ref)) {
    const long long i = ref.cast<long long>();
    if (i < 0 || i >= count) {
      throw InputError(path, "a " + what + " index in [0, " + std::to_string(count) + ")",
                       std::to_string(i));
    }
    return static_cast<int>(i);
  }
  throw InputError(path, "a " + what + " id (str) or index (int)",
                   py::repr(ref).cast<std::string>());
}

py::object RobotRef(const allocation::Problem& p, int r) {
  if (r < 0) return py::none();
  return py::str(p.robots[r].id);
}

py::object TaskRef(const allocation::Problem& p, int t) {
  if (t < 0) return py::none();
  return py::str(p.tasks[t].id);
}

py::list RobotRefs(const allocation::Problem& p, const std::vector<int>& robots) {
  py::list l;
  for (int r : robots) l.append(RobotRef(p, r));
  return l;
}

}  // namespace

Tree ToTree(py::handle v, const std::string& path) {
  if (v.is_none()) return Tree::Null(path);
  // bool before int: Python's bool is an int.
  if (py::isinstance<py::bool_>(v)) return Tree::Bool(v.cast<bool>(), path);
  if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)) {
    return Tree::Number(v.cast<double>(), path);
  }
  if (py::isinstance<py::str>(v)) return Tree::String(v.cast<std::string>(), path);
  if (py::isinstance<py::dict>(v)) {
    Tree map = Tree::Map(path);
    for (auto [key, value] : v.cast<py::dict>()) {
      if (!py::isinstance<py::str>(key)) {
        throw InputError(path, "string keys", py::repr(key).cast<std::string>());
      }
      const std::string k = key.cast<std::string>();
      map.Set(k, ToTree(value, path.empty() ? k : path + "." + k));
    }
    return map;
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    Tree list = Tree::List(path);
    int i = 0;
    for (py::handle item : v) list.Add(ToTree(item, path + "[" + std::to_string(i++) + "]"));
    return list;
  }
  throw InputError(path, "None, a bool, number, string, list or dict",
                   py::repr(v).cast<std::string>());
}

py::object FromTree(const Tree& t) {
  switch (t.kind()) {
    case Tree::Kind::kNull: return py::none();
    case Tree::Kind::kBool: return py::bool_(t.AsBool());
    case Tree::Kind::kNumber: return py::float_(t.AsNumber());
    case Tree::Kind::kString: return py::str(t.AsString());
    case Tree::Kind::kList: {
      py::list l;
      for (const Tree& i : t.AsList()) l.append(FromTree(i));
      return l;
    }
    case Tree::Kind::kMap: {
      py::dict d;
      for (const auto& [k, v] : t.AsMap()) d[py::str(k)] = FromTree(v);
      return d;
    }
  }
  return py::none();
}

py::dict ProblemToPython(const allocation::Problem& p) {
  py::dict out;
  out["name"] = p.name;
  out["time"] = p.time;
  py::list dims;
  for (const auto& d : p.space.dimensions) dims.append(d.name);
  out["dimensions"] = dims;
  py::list robots;
  for (const allocation::Robot& r : p.robots) {
    py::dict rd;
    rd["id"] = r.id;
    rd["type"] = r.type;
    py::list devices;
    for (const allocation::Device& d : r.devices) {
      py::dict dd;
      dd["kind"] = d.kind;
      dd["name"] = d.name;
      dd["attributes"] = Numbers(d.attributes);
      devices.append(dd);
    }
    rd["devices"] = devices;
    rd["resources"] = py::cast(r.resources);
    rd["group"] = py::cast(r.group);
    rd["busy"] = r.busy;
    rd["pose"] = r.pose ? py::object(PoseTuple(r.pose->x, r.pose->y, r.pose->theta)) : py::none();
    robots.append(rd);
  }
  out["robots"] = robots;
  py::list tasks;
  for (const allocation::Task& t : p.tasks) {
    py::dict td;
    td["id"] = t.id;
    td["type"] = t.type;
    td["value"] = t.value;
    td["priority"] = t.priority;
    td["arrival"] = t.arrival;
    td["place"] = t.place ? py::object(PoseTuple(t.place->x, t.place->y, t.place->theta)) : py::none();
    py::list needs;
    for (const allocation::Need& n : t.needs) {
      py::dict nd;
      nd["slot"] = n.slot;
      nd["kind"] = n.kind;
      nd["count"] = n.count;
      nd["min"] = Numbers(n.min);
      nd["weight"] = n.weight;
      needs.append(nd);
    }
    td["needs"] = needs;
    py::list constraints;
    for (const allocation::Constraint& c : t.constraints) {
      py::dict cd;
      cd["kind"] = c.kind == allocation::Constraint::Kind::kSame ? "same" : "different";
      cd["slots"] = py::cast(c.slots);
      constraints.append(cd);
    }
    td["constraints"] = constraints;
    td["coalition_requires"] = py::cast(t.coalition_requires);
    td["robot_requires"] = py::cast(t.robot_requires);
    td["max_size"] = t.max_size;
    td["params"] = FromTree(t.params);
    tasks.append(td);
  }
  out["tasks"] = tasks;
  return out;
}

allocation::Result ToAllocationResult(py::handle answer, const allocation::Problem& p,
                                      const std::string& method) {
  allocation::Result result;
  result.method = method;
  if (answer.is_none()) return result;  // nothing assigned this round
  if (!py::isinstance<py::list>(answer) && !py::isinstance<py::tuple>(answer)) {
    throw InputError(method, "a list of assignments", py::repr(answer).cast<std::string>());
  }
  const int robots = static_cast<int>(p.robots.size());
  const int tasks = static_cast<int>(p.tasks.size());
  const auto robot_id = [&p](const std::string& id) { return p.RobotIndex(id); };
  const auto task_id = [&p](const std::string& id) { return p.TaskIndex(id); };
  int i = 0;
  for (py::handle item : answer) {
    const std::string at = method + "[" + std::to_string(i++) + "]";
    allocation::Assignment a;
    py::object task_ref, robot_list;
    py::dict d;
    if (py::isinstance<py::dict>(item)) {
      d = item.cast<py::dict>();
      for (auto [key, value] : d) {
        const std::string k = py::str(key).cast<std::string>();
        static const std::vector<std::string> kKeys = {"task", "robots", "score", "score_name",
                                                       "leader", "slots", "details"};
        if (std::find(kKeys.begin(), kKeys.end(), k) == kKeys.end()) {
          throw InputError(at + "." + k, "one of task, robots, score, score_name, leader, slots, details",
                           "an unknown key");
        }
      }
      if (!d.contains("task") || !d.contains("robots")) {
        throw InputError(at, "a dict with task and robots", py::repr(item).cast<std::string>());
      }
      task_ref = d["task"];
      robot_list = d["robots"];
    } else if ((py::isinstance<py::tuple>(item) || py::isinstance<py::list>(item)) && py::len(item) == 2) {
      task_ref = item[py::int_(0)];
      robot_list = item[py::int_(1)];
    } else {
      throw InputError(at, "a dict {task, robots, ...} or a pair (task, robots)",
                       py::repr(item).cast<std::string>());
    }
    a.task = IndexOf(task_ref, tasks, task_id, at + ".task", "task");
    if (!py::isinstance<py::list>(robot_list) && !py::isinstance<py::tuple>(robot_list)) {
      throw InputError(at + ".robots", "a list of robot ids or indices",
                       py::repr(robot_list).cast<std::string>());
    }
    int j = 0;
    for (py::handle r : robot_list) {
      a.robots.push_back(IndexOf(r, robots, robot_id, at + ".robots[" + std::to_string(j++) + "]", "robot"));
    }
    // The model's invariant: members sorted ascending, each once.
    std::sort(a.robots.begin(), a.robots.end());
    if (std::adjacent_find(a.robots.begin(), a.robots.end()) != a.robots.end()) {
      throw InputError(at + ".robots", "each robot once", "a robot listed twice");
    }
    a.score_name = "score";
    if (d) {
      if (d.contains("score")) a.score = d["score"].cast<double>();
      if (d.contains("score_name")) a.score_name = d["score_name"].cast<std::string>();
      if (d.contains("leader") && !d["leader"].is_none()) {
        a.leader = IndexOf(d["leader"], robots, robot_id, at + ".leader", "robot");
      }
      if (d.contains("slots")) {
        for (auto [slot, r] : d["slots"].cast<py::dict>()) {
          const std::string s = py::str(slot).cast<std::string>();
          a.slots[s] = IndexOf(r, robots, robot_id, at + ".slots." + s, "robot");
        }
      }
      if (d.contains("details")) {
        for (auto [k, v] : d["details"].cast<py::dict>()) {
          a.details[py::str(k).cast<std::string>()] = v.cast<double>();
        }
      }
    }
    result.assignments.push_back(std::move(a));
  }
  return result;
}

py::dict AllocationToPython(const allocation::Problem& p, const allocation::Result& r,
                            double total_value, bool trace) {
  py::dict out;
  out["method"] = r.method;
  py::list assignments;
  for (const allocation::Assignment& a : r.assignments) {
    py::dict d;
    d["task"] = TaskRef(p, a.task);
    d["robots"] = RobotRefs(p, a.robots);
    d["score"] = a.score;
    d["score_name"] = a.score_name;
    d["leader"] = RobotRef(p, a.leader);
    py::dict slots;
    for (const auto& [slot, robot] : a.slots) slots[py::str(slot)] = RobotRef(p, robot);
    d["slots"] = slots;
    d["details"] = Numbers(a.details);
    assignments.append(d);
  }
  out["assignments"] = assignments;
  py::list unassigned;
  for (const allocation::Unassigned& u : r.unassigned) {
    py::dict d;
    d["task"] = TaskRef(p, u.task);
    d["reason"] = u.reason;
    unassigned.append(d);
  }
  out["unassigned"] = unassigned;
  py::list plan;
  for (const allocation::PlanStep& s : r.plan) {
    py::dict d;
    d["id"] = s.id;
    d["type"] = s.type;
    d["robots"] = RobotRefs(p, s.robots);
    d["target"] = RobotRef(p, s.target);
    d["enables"] = TaskRef(p, s.enables);
    d["score"] = s.score;
    d["details"] = Numbers(s.details);
    plan.append(d);
  }
  out["plan"] = plan;
  out["idle"] = RobotRefs(p, r.idle);
  out["total_value"] = total_value;
  py::dict stats;
  stats["generated"] = r.stats.generated;
  stats["evaluated"] = r.stats.evaluated;
  stats["feasible"] = r.stats.feasible;
  stats["executable"] = r.stats.executable;
  stats["messages"] = r.stats.messages;
  stats["message_bytes"] = r.stats.message_bytes;
  stats["extra"] = Numbers(r.stats.extra);
  out["stats"] = stats;
  py::list entries;
  if (trace) {
    for (const allocation::TraceEntry& e : r.trace) {
      py::dict d;
      d["step"] = e.step;
      d["task"] = TaskRef(p, e.task);
      d["robots"] = RobotRefs(p, e.robots);
      d["verdict"] = e.verdict;
      d["why"] = e.why;
      d["score"] = e.score;
      entries.append(d);
    }
  }
  out["trace"] = entries;
  return out;
}

py::dict ReadingsToPython(const sim::RobotReadings& readings) {
  py::dict out;
  out["robot"] = readings.robot;
  out["robot_id"] = readings.robot_id;
  py::list devices;
  for (const sim::DeviceReading& d : readings.devices) {
    py::dict dd;
    dd["name"] = d.name;
    dd["kind"] = sim::DeviceKindName(d.kind);
    dd["enabled"] = d.enabled;
    dd["valid"] = d.valid;
    dd["stamp"] = d.stamp;
    dd["updates"] = d.updates;
    switch (d.kind) {
      case sim::DeviceKind::kBumper: {
        dd["contact"] = d.bumper.contact;
        dd["front"] = d.bumper.front;
        dd["back"] = d.bumper.back;
        dd["left"] = d.bumper.left;
        dd["right"] = d.bumper.right;
        py::list contacts;
        for (const sim::BumpContact& c : d.bumper.contacts) {
          py::dict cd;
          cd["body"] = c.body;
          cd["point"] = py::make_tuple(c.point.x, c.point.y);
          cd["side"] = sim::BumpSideName(c.side);
          contacts.append(cd);
        }
        dd["contacts"] = contacts;
        break;
      }
      case sim::DeviceKind::kFiducial: {
        py::list detections;
        for (const sim::FiducialDetection& f : d.fiducial.detections) {
          py::dict fd;
          fd["fiducial_id"] = f.fiducial_id;
          fd["body"] = f.body;
          fd["range"] = f.range;
          fd["bearing"] = f.bearing;
          fd["heading"] = f.heading;
          fd["quality"] = f.quality;
          detections.append(fd);
        }
        dd["detections"] = detections;
        break;
      }
      case sim::DeviceKind::kCamera: {
        py::list blobs;
        for (const sim::CameraBlob& b : d.camera.blobs) {
          py::dict bd;
          bd["body"] = b.body;
          bd["color_name"] = b.color_name;
          bd["fiducial_id"] = b.fiducial_id;
          bd["bearing"] = b.bearing;
          bd["distance"] = b.distance;
          bd["angular_width"] = b.angular_width;
          bd["width_px"] = b.width_px;
          blobs.append(bd);
        }
        dd["blobs"] = blobs;
        break;
      }
      case sim::DeviceKind::kLaser:
      case sim::DeviceKind::kSonar:
        dd["max_range"] = d.scan.max_range;
        dd["bearings"] = DoubleArray(d.scan.bearings);
        dd["ranges"] = DoubleArray(d.scan.ranges);
        dd["hit_body"] = IntArray(d.scan.hit_body);
        break;
      case sim::DeviceKind::kGps:
      case sim::DeviceKind::kOdometry:
        dd["pose"] = PoseTuple(d.pose.pose.x, d.pose.pose.y, d.pose.pose.theta);
        break;
      default:
        break;  // pure resources: no reading beyond valid
    }
    devices.append(dd);
  }
  out["devices"] = devices;
  return out;
}

py::dict TaskRecordToPython(const behaviors::TaskRecord& t) {
  py::dict d;
  d["id"] = t.id;
  d["type"] = t.type;
  d["state"] = behaviors::TaskStateName(t.state);
  d["outcome"] = behaviors::TaskOutcome(t);  // as summary.json names it: "unassigned" too
  d["coalition"] = py::cast(t.coalition);
  d["leader"] = t.leader;
  d["slots"] = py::cast(t.slots);
  d["score"] = t.score;
  d["score_name"] = t.score_name;
  d["announced_at"] = t.announced_at;
  d["allocated_at"] = t.allocated_at;
  d["finished_at"] = t.finished_at;
  d["rounds"] = t.rounds;
  d["reason"] = t.reason;
  d["measured"] = Numbers(t.measured);
  d["faults"] = t.faults;
  d["repairs"] = t.repairs;
  d["failed_members"] = py::cast(t.failed_members);
  d["enables"] = t.enables;
  return d;
}

py::dict RunResultToPython(const live::RunResult& r) {
  py::dict d;
  d["scenario"] = r.scenario;
  d["name"] = r.name;
  d["engine"] = r.engine;
  d["method"] = r.method;
  d["seed"] = r.seed;
  d["simulated"] = r.simulated;
  d["steps"] = r.steps;
  py::list motions;
  for (const sim::BodyMotion& m : r.motions) {
    py::dict md;
    md["kind"] = m.kind == sim::BodyKind::kRobot ? "robot" : "object";
    md["index"] = m.index;
    md["id"] = m.id;
    md["first"] = PoseTuple(m.first.x, m.first.y, m.first.theta);
    md["last"] = PoseTuple(m.last.x, m.last.y, m.last.theta);
    md["distance"] = m.distance;
    md["displacement"] = m.displacement;
    md["rotation"] = m.rotation;
    motions.append(md);
  }
  d["motions"] = motions;
  py::list tasks;
  for (const behaviors::TaskRecord& t : r.tasks) tasks.append(TaskRecordToPython(t));
  d["tasks"] = tasks;
  if (r.counts) {
    py::dict c;
    c["completed"] = r.counts->completed;
    c["failed"] = r.counts->failed;
    c["completed_despite_faults"] = r.counts->completed_despite_faults;
    c["faults_injected"] = r.counts->faults_injected;
    c["faults_detected"] = r.counts->faults_detected;
    c["repairs"] = r.counts->repairs;
    d["counts"] = c;
  } else {
    d["counts"] = py::none();
  }
  py::list criteria;
  for (const live::CriterionResult& c : r.criteria) {
    py::dict cd;
    cd["text"] = c.text;
    cd["measured"] = c.measured;
    cd["passed"] = c.passed;
    cd["where"] = c.mark.file + ":" + std::to_string(c.mark.line);
    criteria.append(cd);
  }
  d["criteria"] = criteria;
  d["passed"] = r.passed;
  d["wall_seconds"] = r.wall_seconds;
  py::dict phases;
  phases["allocation"] = r.phases.allocation;
  phases["sensing"] = r.phases.sensing;
  phases["physics"] = r.phases.physics;
  phases["behaviors"] = r.phases.behaviors;
  phases["recording"] = r.phases.recording;
  phases["other"] = r.phases.other;
  d["phases"] = phases;
  return d;
}

}  // namespace coalesce::python
