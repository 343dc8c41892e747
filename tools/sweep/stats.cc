// The statistics of summary.md: Wilson intervals, quantiles, McNemar's and
// Wilcoxon's paired tests. Written out (no statistics library in Debian's
// C++ set), checked against textbook values in tests/sweep/stats_test.cc.
#include <algorithm>
#include <cmath>
#include <vector>

#include "tools/sweep/sweep.h"

namespace coalesce::sweep {

Interval Wilson(int k, int n) {
  if (n <= 0) return {0, 1};
  const double z = 1.959963984540054;
  const double p = static_cast<double>(k) / n;
  const double denom = 1 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / denom;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1) * q;
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

double McNemarP(int b, int c) {
  // Exact: under the null each discordant pair goes either way with 1/2.
  const int n = b + c;
  if (n == 0) return 1;
  const int k = std::min(b, c);
  double tail = 0;
  for (int i = 0; i <= k; ++i) {
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) -
                     n * std::log(2.0));
  }
  return std::min(1.0, 2 * tail);
}

double WilcoxonP(const std::vector<double>& differences) {
  std::vector<double> d;
  for (double x : differences) {
    if (x != 0) d.push_back(x);
  }
  const int n = static_cast<int>(d.size());
  if (n == 0) return 1;
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return std::fabs(d[a]) < std::fabs(d[b]); });
  // Midranks for ties.
  std::vector<double> rank(n);
  bool ties = false;
  double tie_term = 0;
  for (int i = 0; i < n;) {
    int j = i;
    while (j + 1 < n && std::fabs(d[order[j + 1]]) == std::fabs(d[order[i]])) ++j;
    const double r = (i + j) / 2.0 + 1;
    for (int k = i; k <= j; ++k) rank[order[k]] = r;
    const double t = j - i + 1;
    if (t > 1) ties = true;
    tie_term += t * t * t - t;
    i = j + 1;
  }
  double w_plus = 0;
  for (int i = 0; i < n; ++i) {
    if (d[i] > 0) w_plus += rank[i];
  }
  const double total = n * (n + 1) / 2.0;
  if (!ties && n <= 25) {
    // Exact null distribution of W+ (every sign pattern equally likely),
    // counted by dynamic programming over the integer ranks 1..n.
    const int max_sum = n * (n + 1) / 2;
    std::vector<double> count(max_sum + 1, 0);
    count[0] = 1;
    for (int r = 1; r <= n; ++r) {
      for (int s = max_sum; s >= r; --s) count[s] += count[s - r];
    }
    const int w = static_cast<int>(std::lround(std::min(w_plus, total - w_plus)));
    double tail = 0;
    for (int s = 0; s <= w; ++s) tail += count[s];
    return std::min(1.0, 2 * tail / std::pow(2.0, n));
  }
  const double mean = total / 2;
  const double var = n * (n + 1.0) * (2 * n + 1.0) / 24.0 - tie_term / 48.0;
  if (var <= 0) return 1;
  const double z = (std::fabs(w_plus - mean) - 0.5) / std::sqrt(var);
  return std::min(1.0, std::erfc(std::max(0.0, z) / std::sqrt(2.0)));
}

}  // namespace coalesce::sweep
