#include "allocation/requirements.h"

#include <algorithm>
#include <functional>
#include <set>
#include <sstream>

namespace coalesce::allocation {
namespace {

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// One device slot of the task: need `need`, copy `copy` of its count.
struct Slot {
  int need = 0;
  int copy = 0;
  std::string name;                   // empty for unnamed slots
  std::vector<std::pair<int, int>> candidates;  // (robot index, device index)
};

// Backtracking over slots, most constrained first. `taken` marks used
// devices; `filler` the robot that fills each slot so far (-1: open).
class SlotSearch {
 public:
  SlotSearch(const Task& task, std::vector<Slot> slots, bool use_constraints)
      : task_(task), use_constraints_(use_constraints), slots_(std::move(slots)), filler_(slots_.size(), -1),
        device_(slots_.size(), -1) {
    for (size_t i = 0; i < slots_.size(); ++i) {
      if (!slots_[i].name.empty()) slot_index_[slots_[i].name] = static_cast<int>(i);
    }
    order_.resize(slots_.size());
    for (size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
    std::stable_sort(order_.begin(), order_.end(), [this](int a, int b) {
      return slots_[a].candidates.size() < slots_[b].candidates.size();
    });
    // Copies of one need share one candidate list and were pushed adjacent,
    // so the stable sort keeps them adjacent: Fill() then takes them in
    // increasing candidate order and never revisits permutations.
  }

  bool Run() { return Fill(0); }
  int FillerOf(int slot) const { return filler_[slot]; }

 private:
  bool Consistent() const {
    if (!use_constraints_) return true;
    for (const Constraint& c : task_.constraints) {
      std::vector<int> fillers;
      for (const std::string& s : c.slots) {
        auto it = slot_index_.find(s);
        if (it == slot_index_.end()) continue;
        if (filler_[it->second] >= 0) fillers.push_back(filler_[it->second]);
      }
      if (c.kind == Constraint::Kind::kSame) {
        for (int f : fillers) {
          if (f != fillers[0]) return false;
        }
      } else {
        std::sort(fillers.begin(), fillers.end());
        if (std::adjacent_find(fillers.begin(), fillers.end()) != fillers.end()) return false;
      }
    }
    return true;
  }

  bool Fill(size_t k) {
    if (k == order_.size()) return true;
    const int s = order_[k];
    const Slot& slot = slots_[s];
    // Symmetry breaking within one unnamed need: candidates strictly after the
    // previous copy's.
    size_t start = 0;
    if (slot.name.empty() && k > 0 && slots_[order_[k - 1]].need == slot.need) {
      start = static_cast<size_t>(device_[order_[k - 1]]) + 1;
    }
    for (size_t c = start; c < slot.candidates.size(); ++c) {
      const auto& cand = slot.candidates[c];
      if (taken_.count(cand) > 0) continue;
      taken_.insert(cand);
      filler_[s] = cand.first;
      device_[s] = static_cast<int>(c);
      if (Consistent() && Fill(k + 1)) return true;
      taken_.erase(cand);
      filler_[s] = -1;
      device_[s] = -1;
    }
    return false;
  }

  const Task& task_;
  bool use_constraints_;
  std::vector<Slot> slots_;
  std::vector<int> filler_;
  std::vector<int> device_;  // candidate index per slot
  std::vector<int> order_;
  std::map<std::string, int> slot_index_;
  std::set<std::pair<int, int>> taken_;
};

}  // namespace

std::vector<double> CombineResources(const Problem& problem, const std::vector<int>& robots) {
  const auto& dims = problem.space.dimensions;
  std::vector<double> out(dims.size(), 0.0);
  bool first = true;
  for (int r : robots) {
    const std::vector<double>& res = problem.robots[r].resources;
    for (size_t d = 0; d < dims.size(); ++d) {
      const double v = d < res.size() ? res[d] : 0.0;
      if (first) {
        out[d] = v;
        continue;
      }
      switch (dims[d].combine) {
        case Combine::kSum: out[d] += v; break;
        case Combine::kMax: out[d] = std::max(out[d], v); break;
        case Combine::kMin: out[d] = std::min(out[d], v); break;
      }
    }
    first = false;
  }
  return out;
}

bool DeviceFillsNeed(const Device& device, const Need& need) {
  if (!need.Accepts(device.kind)) return false;
  for (const auto& [key, min] : need.min) {
    auto it = device.attributes.find(key);
    if (it == device.attributes.end() || it->second < min) return false;
  }
  return true;
}

bool MeetsTask(const Problem& problem, int task, const std::vector<int>& robots,
               std::string* why, std::map<std::string, int>* slots) {
  const auto fail = [why](std::string reason) {
    if (why != nullptr) *why = std::move(reason);
    return false;
  };
  if (task < 0 || task >= static_cast<int>(problem.tasks.size())) return fail("no such task");
  const Task& t = problem.tasks[task];
  const auto& dims = problem.space.dimensions;
  if (robots.empty()) return fail("the coalition is empty");
  for (size_t i = 0; i < robots.size(); ++i) {
    if (robots[i] < 0 || robots[i] >= static_cast<int>(problem.robots.size())) {
      return fail("robot index " + std::to_string(robots[i]) + " out of range");
    }
    for (size_t j = 0; j < i; ++j) {
      if (robots[j] == robots[i]) return fail("robot " + problem.robots[robots[i]].id + " twice");
    }
  }
  // (e) busy robots serve their current task; robots out of its reach
  // cannot get there.
  for (int r : robots) {
    if (problem.robots[r].busy) return fail("robot " + problem.robots[r].id + " is busy");
    if (!t.Reaches(r)) return fail("robot " + problem.robots[r].id + " has no way to the task's place");
  }
  // (d)
  if (t.max_size > 0 && static_cast<int>(robots.size()) > t.max_size) {
    return fail(std::to_string(robots.size()) + " robots exceed max_size " +
                std::to_string(t.max_size));
  }
  // (c) Ren et al.'s robot-level screening.
  for (size_t d = 0; d < t.robot_requires.size() && d < dims.size(); ++d) {
    if (t.robot_requires[d] <= 0) continue;
    for (int r : robots) {
      const auto& res = problem.robots[r].resources;
      const double v = d < res.size() ? res[d] : 0.0;
      if (v < t.robot_requires[d]) {
        return fail("robot " + problem.robots[r].id + " has " + dims[d].name + " " + Num(v) +
                    " < " + Num(t.robot_requires[d]) + " required of every member");
      }
    }
  }
  // (b) the coalition vector, combined per dimension (Ren et al., eq. 3-4).
  if (!t.coalition_requires.empty()) {
    const std::vector<double> have = CombineResources(problem, robots);
    for (size_t d = 0; d < t.coalition_requires.size() && d < dims.size(); ++d) {
      if (t.coalition_requires[d] > 0 && have[d] < t.coalition_requires[d]) {
        return fail("coalition has " + dims[d].name + " " + Num(have[d]) + " < " +
                    Num(t.coalition_requires[d]) + " required");
      }
    }
  }
  // (a) device slots and locational constraints.
  if (!t.needs.empty()) {
    std::vector<int> sorted = robots;
    std::sort(sorted.begin(), sorted.end());
    std::vector<Slot> all;
    for (size_t n = 0; n < t.needs.size(); ++n) {
      const Need& need = t.needs[n];
      std::vector<std::pair<int, int>> candidates;
      for (int r : sorted) {
        const auto& devices = problem.robots[r].devices;
        for (size_t j = 0; j < devices.size(); ++j) {
          if (DeviceFillsNeed(devices[j], need)) candidates.emplace_back(r, static_cast<int>(j));
        }
      }
      if (static_cast<int>(candidates.size()) < need.count) {
        std::string slot = need.slot.empty() ? "" : " (slot " + need.slot + ")";
        return fail("needs " + std::to_string(need.count) + " " + need.kind + slot + ", " +
                    std::to_string(candidates.size()) + " qualifying device(s) in the coalition");
      }
      for (int c = 0; c < need.count; ++c) {
        all.push_back(Slot{static_cast<int>(n), c, need.slot, candidates});
      }
    }
    // Without the constraints first, so the reason names the real shortage.
    if (!t.constraints.empty() && !SlotSearch(t, all, false).Run()) {
      return fail("the devices cannot fill every slot (one device per slot)");
    }
    SlotSearch search(t, all, true);
    if (!search.Run()) {
      return fail(t.constraints.empty()
                      ? "the devices cannot fill every slot (one device per slot)"
                      : "no filling of the slots meets the locational constraints");
    }
    if (slots != nullptr) {
      slots->clear();
      for (size_t s = 0; s < all.size(); ++s) {
        if (!all[s].name.empty()) (*slots)[all[s].name] = search.FillerOf(static_cast<int>(s));
      }
    }
  } else if (slots != nullptr) {
    slots->clear();
  }
  return true;
}


TaskChecker::TaskChecker(const Problem& problem, int task)
    : problem_(problem), task_(problem.tasks[task]) {
  const Task& t = task_;
  n_needs_ = static_cast<int>(t.needs.size());
  std::map<std::string, int> slot_index;
  for (int n = 0; n < n_needs_; ++n) {
    for (int c = 0; c < t.needs[n].count; ++c) {
      if (!t.needs[n].slot.empty()) slot_index[t.needs[n].slot] = static_cast<int>(slots_.size());
      slots_.push_back({n, !t.needs[n].slot.empty()});
    }
  }
  for (const Constraint& c : t.constraints) {
    std::vector<int> ids;
    for (const std::string& s : c.slots) {
      auto it = slot_index.find(s);
      if (it != slot_index.end()) ids.push_back(it->second);
    }
    constraint_slots_.push_back(ids);
    constraint_same_.push_back(c.kind == Constraint::Kind::kSame);
  }
  const int n_robots = static_cast<int>(problem.robots.size());
  fill_begin_.assign(static_cast<size_t>(n_robots) * n_needs_ + 1, 0);
  for (int r = 0; r < n_robots; ++r) {
    const auto& devices = problem.robots[r].devices;
    for (int n = 0; n < n_needs_; ++n) {
      fill_begin_[static_cast<size_t>(r) * n_needs_ + n] = static_cast<int>(fill_devices_.size());
      for (size_t j = 0; j < devices.size(); ++j) {
        if (DeviceFillsNeed(devices[j], t.needs[n])) fill_devices_.push_back(static_cast<int>(j));
      }
    }
  }
  fill_begin_.back() = static_cast<int>(fill_devices_.size());
  candidates_.resize(n_needs_);
  filler_.assign(slots_.size(), -1);
  device_.assign(slots_.size(), -1);
  used_.assign(slots_.size(), {-1, -1});
}

bool TaskChecker::Meets(const std::vector<int>& robots, const std::vector<double>* combined) const {
  // (e), (d), (c), (b) exactly as MeetsTask, in its order.
  const Task& t = task_;
  const auto& dims = problem_.space.dimensions;
  if (robots.empty()) return false;
  // Strictly ascending (how the enumerations call it) has no duplicates.
  if (std::adjacent_find(robots.begin(), robots.end(), std::greater_equal<int>()) != robots.end()) {
    for (size_t i = 0; i < robots.size(); ++i) {
      for (size_t j = 0; j < i; ++j) {
        if (robots[j] == robots[i]) return false;
      }
    }
  }
  for (int r : robots) {
    if (problem_.robots[r].busy || !t.Reaches(r)) return false;
  }
  if (t.max_size > 0 && static_cast<int>(robots.size()) > t.max_size) return false;
  for (size_t d = 0; d < t.robot_requires.size() && d < dims.size(); ++d) {
    if (t.robot_requires[d] <= 0) continue;
    for (int r : robots) {
      const auto& res = problem_.robots[r].resources;
      const double v = d < res.size() ? res[d] : 0.0;
      if (v < t.robot_requires[d]) return false;
    }
  }
  if (!t.coalition_requires.empty() && combined != nullptr) {
    for (size_t d = 0; d < t.coalition_requires.size() && d < dims.size(); ++d) {
      if (t.coalition_requires[d] > 0 && (*combined)[d] < t.coalition_requires[d]) return false;
    }
  } else if (!t.coalition_requires.empty()) {
    // CombineResources, in the members' order, without its allocation.
    have_.assign(dims.size(), 0.0);
    bool first = true;
    for (int r : robots) {
      const std::vector<double>& res = problem_.robots[r].resources;
      for (size_t d = 0; d < dims.size(); ++d) {
        const double v = d < res.size() ? res[d] : 0.0;
        if (first) {
          have_[d] = v;
          continue;
        }
        switch (dims[d].combine) {
          case Combine::kSum: have_[d] += v; break;
          case Combine::kMax: have_[d] = std::max(have_[d], v); break;
          case Combine::kMin: have_[d] = std::min(have_[d], v); break;
        }
      }
      first = false;
    }
    for (size_t d = 0; d < t.coalition_requires.size() && d < dims.size(); ++d) {
      if (t.coalition_requires[d] > 0 && have_[d] < t.coalition_requires[d]) return false;
    }
  }
  return t.needs.empty() || MeetsNeeds(robots);
}

bool TaskChecker::MeetsNeeds(const std::vector<int>& robots) const {
  // (a): the candidates of each need in robot order, as MeetsTask lists them.
  sorted_.assign(robots.begin(), robots.end());
  if (!std::is_sorted(sorted_.begin(), sorted_.end())) std::sort(sorted_.begin(), sorted_.end());
  for (int n = 0; n < n_needs_; ++n) {
    auto& cands = candidates_[n];
    cands.clear();
    for (int r : sorted_) {
      const size_t at = static_cast<size_t>(r) * n_needs_ + n;
      for (int i = fill_begin_[at]; i < fill_begin_[at + 1]; ++i) {
        cands.emplace_back(r, fill_devices_[i]);
      }
    }
    if (static_cast<int>(cands.size()) < task_.needs[n].count) return false;
  }
  // Most constrained slot first; the stable sort keeps the copies of one
  // need adjacent, which the symmetry breaking in Fill relies on.
  order_.resize(slots_.size());
  for (size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
  std::stable_sort(order_.begin(), order_.end(), [this](int a, int b) {
    return candidates_[slots_[a].need].size() < candidates_[slots_[b].need].size();
  });
  std::fill(filler_.begin(), filler_.end(), -1);
  std::fill(device_.begin(), device_.end(), -1);
  std::fill(used_.begin(), used_.end(), std::pair<int, int>{-1, -1});
  return Fill(0);
}

bool TaskChecker::Consistent() const {
  for (size_t c = 0; c < constraint_slots_.size(); ++c) {
    const std::vector<int>& ids = constraint_slots_[c];
    for (size_t i = 0; i < ids.size(); ++i) {
      const int a = filler_[ids[i]];
      if (a < 0) continue;
      for (size_t j = i + 1; j < ids.size(); ++j) {
        const int b = filler_[ids[j]];
        if (b < 0) continue;
        if (constraint_same_[c] ? a != b : a == b) return false;
      }
    }
  }
  return true;
}

bool TaskChecker::Fill(size_t k) const {
  if (k == order_.size()) return true;
  const int s = order_[k];
  const auto& cands = candidates_[slots_[s].need];
  // Copies of one unnamed need take candidates in increasing order only.
  size_t start = 0;
  if (!slots_[s].named && k > 0 && slots_[order_[k - 1]].need == slots_[s].need) {
    start = static_cast<size_t>(device_[order_[k - 1]]) + 1;
  }
  for (size_t c = start; c < cands.size(); ++c) {
    bool in_use = false;
    for (size_t i = 0; i < k && !in_use; ++i) in_use = used_[order_[i]] == cands[c];
    if (in_use) continue;
    used_[s] = cands[c];
    filler_[s] = cands[c].first;
    device_[s] = static_cast<int>(c);
    if (Consistent() && Fill(k + 1)) return true;
    used_[s] = {-1, -1};
    filler_[s] = -1;
    device_[s] = -1;
  }
  return false;
}

}  // namespace coalesce::allocation
