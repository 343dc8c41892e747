// A run's expectations as JUnit XML, the report format CI systems (GitLab,
// Jenkins, GitHub test reporters) read: one <testsuite> per run, one
// <testcase> per criterion with its measured value, and a <failure> with the
// message when it failed.
#ifndef COALESCE_BEHAVIORS_LIVE_JUNIT_H_
#define COALESCE_BEHAVIORS_LIVE_JUNIT_H_

#include <string>

#include "behaviors/live/run.h"

namespace coalesce::live {

// The XML document for `result`.
std::string JunitXml(const RunResult& result);

// Writes JunitXml(result) to `path` atomically (a temporary file beside it,
// renamed over it), creating the parent folder; std::runtime_error when it
// cannot.
void WriteJunit(const std::string& path, const RunResult& result);

// `text` with &, <, >, " and ' escaped, and characters XML 1.0 forbids
// (control characters other than tab, newline, return) dropped.
std::string XmlEscape(const std::string& text);

}  // namespace coalesce::live

#endif  // COALESCE_BEHAVIORS_LIVE_JUNIT_H_
