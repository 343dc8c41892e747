// The one table of device kinds and their numeric attributes: unit, default
// and valid range. Loaders resolve defaults once from it (sim/world_file.cc
// for worlds and scenarios, the problem loader for allocation files), so a
// device always carries every attribute of its kind and code reads them with
// an accessor that requires them, never with a fallback of its own.
//
// It lives in allocation/ because both layers need it and allocation is the
// lower one: sim links coalesce_allocation PUBLIC, allocation never sees sim.
// Documented in worlds/README.md ("Device attributes"); `coalesce list
// devices` prints it.
#ifndef COALESCE_ALLOCATION_DEVICE_ATTRIBUTES_H_
#define COALESCE_ALLOCATION_DEVICE_ATTRIBUTES_H_

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace coalesce::allocation {

// One numeric attribute of a built-in device kind. Valid values are in
// [min, max], or (min, max] when `min_open`; whole numbers only when `whole`.
struct DeviceAttribute {
  std::string name;
  std::string unit;        // "deg", "m", "Hz", "rad", "N", "kg", "" (a count)
  double default_value = 0;
  double min = 0;
  double max = 0;
  bool min_open = false;
  bool whole = false;
  std::string why;         // where the default comes from, when it was disputed
};

// A built-in device kind and every attribute it has.
struct DeviceKindSpec {
  std::string kind;
  std::string what;        // one line for `coalesce list devices`
  std::vector<DeviceAttribute> attributes;
};

// Every built-in kind (bumper, camera, fiducial, laser, sonar, gps, odometry,
// arm, container, comm), in that order.
const std::vector<DeviceKindSpec>& DeviceTable();

// The attributes every kind has, built-in or declared by a scenario's
// resource_space: the sensor system schedules every device at its `rate`.
const std::vector<DeviceAttribute>& CommonDeviceAttributes();

// The built-in kind `kind` ("localization" is gps, as the sensors read it),
// or nullptr (a kind a scenario declares).
const DeviceKindSpec* FindDeviceKind(const std::string& kind);

// Attribute `name` of `kind`: the kind's own or a common one; nullptr when
// neither has it (then a built-in kind rejects it, a declared kind accepts it
// as a resource amount).
const DeviceAttribute* FindDeviceAttribute(const std::string& kind, const std::string& name);

// Whether `value` is valid for `a`; the range as loaders word it
// ("a number in (0, 360]", "a whole number in [1, 4096]").
bool InRange(const DeviceAttribute& a, double value);
std::string ExpectedRange(const DeviceAttribute& a);

// What is wrong with attribute `key` = `value` of a device of `kind`, in the
// loaders' "expected X, got Y" words: a built-in kind's unknown key or a
// value out of range. nullopt when it is fine; a declared kind's own
// attributes are resource amounts the caller bounds.
struct AttributeIssue {
  std::string expected;
  std::string got;
};
std::optional<AttributeIssue> CheckDeviceAttribute(const std::string& kind, const std::string& key,
                                                   double value);

// The attribute names of `kind`, "rate|fov|range|..." (for error messages).
std::string AttributeNames(const std::string& kind);

// Adds the default of every attribute of `kind` (and the common ones) that
// `attributes` lacks. Loaders call it once per device; idempotent.
void ResolveDeviceDefaults(const std::string& kind, std::map<std::string, double>& attributes);

// The value of `key`, which the loader resolved. A missing key is a broken
// invariant (a device built in code without ResolveDeviceDefaults): throws
// std::logic_error naming the device instead of guessing a value.
double RequireAttribute(const std::map<std::string, double>& attributes, const std::string& kind,
                        const std::string& name, const std::string& key);

}  // namespace coalesce::allocation

#endif  // COALESCE_ALLOCATION_DEVICE_ATTRIBUTES_H_
