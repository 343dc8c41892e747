// Exact dynamic programme over subsets, one task at a time:
//   f_t(S) = max over T subset of S of  f_{t-1}(S \ T) + v(T, t),
// so f_m(all agents) is the optimum. Without the partition convention an agent
// may stay idle and a task unassigned, so f_0 = 0 everywhere and f_t is
// monotone in S; then a coalition T only matters for task t when v(T, t) > 0
// and v(T, t) beats every proper subset of T (otherwise that subset, with the
// rest idle, is at least as good): the dominated rows are pruned before the
// superset sweep. With the partition convention f_0 is 0 at the empty set and
// -inf elsewhere, every T (the empty one included) is tried, and the last task
// is evaluated at the full set only.
#include "allocation/explicit_form.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace coalesce::allocation {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

void CheckExplicit(const ExplicitProblem& p) {
  if (p.n_agents < 0 || p.n_agents > 25) {
    throw std::invalid_argument("n_agents must be in [0, 25], got " + std::to_string(p.n_agents));
  }
  if (p.n_tasks < 0) throw std::invalid_argument("n_tasks must be >= 0");
  const size_t rows = size_t{1} << p.n_agents;
  if (p.values.size() != rows) {
    throw std::invalid_argument("values needs 2^" + std::to_string(p.n_agents) + " = " +
                                std::to_string(rows) + " rows, got " +
                                std::to_string(p.values.size()));
  }
  for (size_t c = 0; c < rows; ++c) {
    if (p.values[c].size() != static_cast<size_t>(p.n_tasks)) {
      throw std::invalid_argument("values[" + std::to_string(c) + "] needs " +
                                  std::to_string(p.n_tasks) + " numbers, got " +
                                  std::to_string(p.values[c].size()));
    }
  }
}

}  // namespace

ExplicitSolution SolveExplicit(const ExplicitProblem& p) {
  CheckExplicit(p);
  const int n = p.n_agents;
  const int m = p.n_tasks;
  const std::uint32_t full = (std::uint32_t{1} << n) - 1;
  const size_t rows = size_t{1} << n;
  ExplicitSolution sol;
  sol.coalition.assign(m, 0);
  if (m == 0) {
    // Partition with no task cannot place any agent.
    sol.value = (p.partition && n > 0) ? kNegInf : 0.0;
    return sol;
  }

  std::vector<double> prev(rows), cur(rows), v(rows);
  // choice[t][S]: the coalition task t takes when agents S remain for tasks 0..t.
  std::vector<std::vector<std::uint32_t>> choice(m, std::vector<std::uint32_t>(rows, 0));
  if (p.partition) {
    std::fill(prev.begin(), prev.end(), kNegInf);
    prev[0] = 0;
  } else {
    std::fill(prev.begin(), prev.end(), 0.0);
  }
  long long states = 0;
  std::vector<std::uint32_t> useful;
  std::vector<double> best_sub(rows);
  std::vector<std::uint32_t> arg_sub(rows);

  for (int t = 0; t < m; ++t) {
    // A contiguous column: the row-major input is cache-hostile.
    for (size_t c = 0; c < rows; ++c) v[c] = p.values[c][t];
    std::vector<std::uint32_t>& ch = choice[t];
    const bool last = t == m - 1;
    if (!p.partition) {
      // best_sub[T] = g(T) = max(0, max of v over the non-empty subsets of T),
      // the 0 being the idle option; T is useful only when v(T) beats g of
      // every T minus one agent.
      // arg_sub[T]: the subset attaining g(T) (0: idle).
      useful.clear();
      best_sub[0] = 0;
      arg_sub[0] = 0;
      for (size_t T = 1; T < rows; ++T) {
        double b = 0;
        std::uint32_t arg = 0;
        for (std::uint32_t rest = static_cast<std::uint32_t>(T); rest != 0; rest &= rest - 1) {
          const std::uint32_t sub = static_cast<std::uint32_t>(T) & ~(rest & (~rest + 1));
          if (best_sub[sub] > b) {
            b = best_sub[sub];
            arg = arg_sub[sub];
          }
        }
        if (v[T] > b) {
          useful.push_back(static_cast<std::uint32_t>(T));
          best_sub[T] = v[T];
          arg_sub[T] = static_cast<std::uint32_t>(T);
        } else {
          best_sub[T] = b;
          arg_sub[T] = arg;
        }
      }
      cur = prev;
      std::fill(ch.begin(), ch.end(), 0u);
      if (t == 0 && !last) {
        // f_0 = 0: the first task alone takes the best subset of S, g(S).
        for (size_t S = 0; S < rows; ++S) {
          cur[S] = best_sub[S];
          ch[S] = arg_sub[S];
        }
        states += static_cast<long long>(rows);
      } else if (last) {
        double best = prev[full];
        std::uint32_t arg = 0;
        for (std::uint32_t T : useful) {
          const double val = prev[full ^ T] + v[T];
          if (val > best) { best = val; arg = T; }
        }
        states += static_cast<long long>(useful.size());
        cur[full] = best;
        ch[full] = arg;
      } else {
        for (std::uint32_t T : useful) {
          const std::uint32_t comp = full ^ T;
          const double vt = v[T];
          // Every superset S = T | x with x a submask of the complement.
          std::uint32_t x = comp;
          while (true) {
            const double val = prev[x] + vt;
            const std::uint32_t S = x | T;
            const bool better = val > cur[S];
            cur[S] = better ? val : cur[S];
            ch[S] = better ? T : ch[S];
            if (x == 0) break;
            x = (x - 1) & comp;
          }
          states += 1LL << __builtin_popcount(comp);
        }
      }
    } else {
      // From the second task on f_{t-1} is finite everywhere (f_1(S) = v(S, 0)),
      // so the inner loop needs no -inf test; the selects compile to
      // conditional moves, which keeps the loop free of unpredictable branches.
      // Submasks come in pairs, with and without S's lowest agent: two
      // independent running maxima halve the loop and its dependency chain.
      const auto eval = [&](std::uint32_t S) {
        states += 1LL << __builtin_popcount(S);
        if (S == 0) {
          cur[0] = prev[0] + v[0];
          ch[0] = 0;
          return;
        }
        const std::uint32_t low = S & (~S + 1);
        const std::uint32_t rest = S ^ low;
        double best0 = kNegInf, best1 = kNegInf;
        std::uint32_t arg0 = 0, arg1 = low;
        for (std::uint32_t T = rest;; T = (T - 1) & rest) {
          const std::uint32_t T1 = T | low;
          const double val0 = prev[S ^ T] + v[T];
          const double val1 = prev[S ^ T1] + v[T1];
          const bool better0 = val0 > best0;
          const bool better1 = val1 > best1;
          best0 = better0 ? val0 : best0;
          arg0 = better0 ? T : arg0;
          best1 = better1 ? val1 : best1;
          arg1 = better1 ? T1 : arg1;
          if (T == 0) break;
        }
        const bool take1 = best1 > best0;
        cur[S] = take1 ? best1 : best0;
        ch[S] = take1 ? arg1 : arg0;
      };
      std::fill(cur.begin(), cur.end(), kNegInf);
      if (t == 0) {
        // f_0 is finite only at the empty set: f_1(S) = v(S, 0).
        for (size_t S = 0; S < rows; ++S) { cur[S] = v[S]; ch[S] = static_cast<std::uint32_t>(S); }
        states += static_cast<long long>(rows);
        if (last) {
          cur.assign(rows, kNegInf);
          cur[full] = v[full];
        }
      } else if (last) {
        eval(full);
      } else {
        for (size_t S = 0; S < rows; ++S) eval(static_cast<std::uint32_t>(S));
      }
    }
    std::swap(prev, cur);
  }
  sol.value = prev[full];
  sol.states = states;
  // Walk the choices back from the last task.
  std::uint32_t S = full;
  for (int t = m - 1; t >= 0; --t) {
    const std::uint32_t T = choice[t][S];
    sol.coalition[t] = T;
    S ^= T;
  }
  return sol;
}

}  // namespace coalesce::allocation
