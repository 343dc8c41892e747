// What the benchmarks share: this thread's CPU clock, medians, and the name
// of the machine the figures were measured on.
#ifndef COALESCE_TOOLS_CLI_BENCH_UTIL_H_
#define COALESCE_TOOLS_CLI_BENCH_UTIL_H_

#include <string>
#include <vector>

namespace coalesce::cli {

// The machine is shared, so benchmark figures are this thread's CPU time,
// not wall time: other processes' load does not inflate them.
double ThreadCpuSeconds();

// The median; for an even count the mean of the two middle values.
double Median(std::vector<double> values);

// "AMD EPYC ... (x86_64, 2 cores)": what the figures were measured on.
std::string MachineDescription();

}  // namespace coalesce::cli

#endif  // COALESCE_TOOLS_CLI_BENCH_UTIL_H_
