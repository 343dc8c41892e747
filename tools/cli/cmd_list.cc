// `coalesce list [methods|tasks|controllers|devices]`: what the registries
// hold, with each entry's help and parameters, including what a program
// registered before calling cli::Main (a user's own method, task type or
// controller), and the device attribute table with units, defaults, ranges.
#include <cstdio>
#include <ostream>
#include <string>

#include "allocation/device_attributes.h"
#include "allocation/method.h"
#include "behaviors/controller_registry.h"
#include "behaviors/task_registry.h"
#include "tools/cli/app.h"

namespace coalesce::cli {
namespace {

constexpr const char* kHelp = R"(usage: coalesce list [methods|tasks|controllers|devices]

Lists the registered allocation methods (allocation.method, --method), task
types (tasks[].type) and controllers (controllers.ROBOT.behavior) with one
line of help each and their parameters (a task type's are its tasks[].numbers
keys), and the built-in device kinds with every attribute's unit, default
and valid range (what a device that does not state the attribute gets);
without an argument, all four.
)";

// "  name                help" with the help aligned.
std::string Row(const std::string& indent, const std::string& name, const std::string& help) {
  std::string head = indent + name;
  if (head.size() < 22) head.resize(22, ' ');
  return head + " " + help + "\n";
}

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// "number, default 0.5, in [0, inf]: cruise speed [m/s]".
std::string ParamRow(const behaviors::NumberParam& p) {
  const std::string unit = p.unit.empty() ? "" : " [" + p.unit + "]";
  const std::string value = p.has_default ? "default " + Number(p.default_value) : "no default";
  return "number, " + value + ", in [" + Number(p.min) + ", " + Number(p.max) + "]: " + p.help + unit;
}

void ListMethods(std::ostream& out) {
  out << "methods:\n";
  for (const allocation::MethodInfo* m : allocation::Registry::Global().List()) {
    out << Row("  ", m->name, m->help);
    for (const allocation::ParamSpec& p : m->params) {
      out << Row("      ", p.name, p.type + ", default " + p.default_value + ", " + p.range + ": " + p.help);
    }
  }
}

void ListTasks(std::ostream& out) {
  out << "tasks:\n";
  for (const behaviors::TaskTypeInfo* t : behaviors::TaskRegistry::Global().List()) {
    out << Row("  ", t->name, t->help);
    for (const behaviors::NumberParam& p : t->params) out << Row("      ", p.name, ParamRow(p));
  }
}

void ListControllers(std::ostream& out) {
  out << "controllers:\n";
  for (const behaviors::ControllerInfo* c : behaviors::ControllerRegistry::Global().List()) {
    out << Row("  ", c->name, c->help);
    for (const behaviors::NumberParam& p : c->params) out << Row("      ", p.name, ParamRow(p));
  }
}

std::string AttributeRow(const allocation::DeviceAttribute& a) {
  std::string text = (a.unit.empty() ? "" : a.unit + ", ") + "default " + Number(a.default_value) +
                     ", " + allocation::ExpectedRange(a).substr(2);  // drop "a "
  return a.why.empty() ? text : text + ": " + a.why;
}

void ListDevices(std::ostream& out) {
  out << "devices:\n";
  for (const allocation::DeviceKindSpec& k : allocation::DeviceTable()) {
    out << Row("  ", k.kind, k.what);
    for (const allocation::DeviceAttribute& a : allocation::CommonDeviceAttributes())
      out << Row("      ", a.name, AttributeRow(a));
    for (const allocation::DeviceAttribute& a : k.attributes) out << Row("      ", a.name, AttributeRow(a));
  }
}

}  // namespace

int ListCommand(const std::vector<std::string>& args, Io& io) {
  if (args.size() > 1) {
    io.err << "coalesce list: expected at most one of methods, tasks, controllers, devices; see 'coalesce list --help'\n";
    return kExitBadInput;
  }
  const std::string what = args.empty() ? "" : args[0];
  if (what == "--help" || what == "-h") {
    io.out << kHelp;
  } else if (what == "methods") {
    ListMethods(io.out);
  } else if (what == "tasks") {
    ListTasks(io.out);
  } else if (what == "controllers") {
    ListControllers(io.out);
  } else if (what == "devices") {
    ListDevices(io.out);
  } else if (what.empty()) {
    ListMethods(io.out);
    ListTasks(io.out);
    ListControllers(io.out);
    ListDevices(io.out);
  } else {
    io.err << "coalesce list: expected methods, tasks, controllers or devices, got '" << what << "'\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace coalesce::cli
