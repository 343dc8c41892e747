// Table I of Ren et al. (section IV-A) and its tasks T1 and T2 in C++, for
// the hierarchical method's tests. Mirrors
// scenarios/papers/ren2021_table1_t1.yaml and ren2021_table1_t2.yaml: the
// files are the source of truth, and hierarchical_file_test.cc checks that
// the loaded files equal these definitions.
#ifndef COALESCE_TESTS_ALLOCATION_REN2021_TABLE1_H_
#define COALESCE_TESTS_ALLOCATION_REN2021_TABLE1_H_

#include <string>
#include <utility>
#include <vector>

#include "allocation/model.h"

namespace coalesce::allocation {

inline ResourceSpace Space(const std::vector<std::pair<std::string, Combine>>& dims) {
  ResourceSpace space;
  for (const auto& [name, rule] : dims) space.dimensions.push_back({name, rule, 0});
  return space;
}

inline Robot MakeRobot(const std::string& id, std::vector<std::string> group,
                       std::vector<double> resources, bool busy = false) {
  Robot r;
  r.id = id;
  r.group = std::move(group);
  r.resources = std::move(resources);
  r.busy = busy;
  return r;
}

inline Task MakeTask(const std::string& id, std::vector<double> coalition,
                     std::vector<double> robot) {
  Task t;
  t.id = id;
  t.value = 1;
  t.coalition_requires = std::move(coalition);
  t.robot_requires = std::move(robot);
  return t;
}

// Table I of the paper, mirroring scenarios/papers/ren2021_table1_t1.yaml and
// _t2.yaml (the files are the source of truth; keep these rows equal to
// them). Columns s1-s7: speed m/s, camera angle deg, camera resolution as
// pixels, laser angle deg, laser range m, payload kg (sum), arm length cm;
// R<i> is R_{4,g,i}, in group path [M1, M2_1 | M2_2, M3_g].
struct TableRow {
  int group;
  double s1, s2, s3, s4, s5, s6, s7;
};
inline constexpr double kPx1024 = 1024.0 * 768, kPx1280 = 1280.0 * 1024, kPx1600 = 1600.0 * 1200,
                 kPx2048 = 2048.0 * 1536;
inline const TableRow kTableI[20] = {
    {1, 0.5, 40, kPx1024, 270, 10, 5, 70}, {1, 0.7, 40, kPx1280, 270, 10, 3, 80},
    {1, 0.5, 90, kPx1280, 270, 10, 4, 70}, {1, 0.5, 40, kPx2048, 270, 10, 1, 70},
    {1, 0.5, 40, kPx1280, 270, 20, 2, 90}, {2, 0.7, 40, kPx1280, 360, 10, 3, 70},
    {2, 0.5, 40, kPx1280, 360, 6, 5, 70},  {2, 0.5, 90, kPx1280, 360, 10, 2, 80},
    {2, 0.5, 40, kPx2048, 360, 10, 3, 70}, {2, 0.5, 40, kPx1280, 360, 20, 5, 90},
    {3, 0.6, 40, kPx1280, 360, 10, 4, 70}, {3, 0.5, 60, kPx1280, 360, 10, 5, 80},
    {3, 0.5, 40, kPx1600, 360, 10, 3, 70}, {3, 0.4, 40, kPx1280, 270, 10, 4, 80},
    {3, 0.5, 40, kPx1280, 360, 12, 5, 90}, {4, 0.6, 90, kPx1600, 360, 12, 5, 90},
    {4, 0.6, 60, kPx2048, 360, 12, 4, 60}, {4, 0.5, 30, kPx1280, 270, 10, 3, 70},
    {4, 0.6, 60, kPx1600, 360, 20, 2, 70}, {4, 0.7, 60, kPx1600, 360, 12, 2, 70},
};

inline Problem TableIProblem() {
  Problem p;
  p.name = "ren2021_table1";
  p.space = Space({{"speed", Combine::kMax},
                   {"camera_angle", Combine::kMax},
                   {"camera_pixels", Combine::kMax},
                   {"laser_angle", Combine::kMax},
                   {"laser_range", Combine::kMax},
                   {"payload", Combine::kSum},  // "the type of resource s6 is a sum one"
                   {"arm_length", Combine::kMax}});
  for (int i = 0; i < 20; ++i) {
    const TableRow& t = kTableI[i];
    p.robots.push_back(MakeRobot("R" + std::to_string(i + 1),
                                 {"M1", t.group <= 2 ? "M2_1" : "M2_2", "M3_" + std::to_string(t.group)},
                                 {t.s1, t.s2, t.s3, t.s4, t.s5, t.s6, t.s7}));
  }
  return p;
}

// Section IV-A: F(T1) = [0.5 40 1280x1024 270 10] = F~_T1.
inline Task TaskT1() {
  const std::vector<double> f = {0.5, 40, kPx1280, 270, 10, 0, 0};
  return MakeTask("T1", f, f);
}
// F(T2) = [0.5 40 1280x1024 270 10 10 70], F~_T2 = [... 10 2 70].
inline Task TaskT2() {
  return MakeTask("T2", {0.5, 40, kPx1280, 270, 10, 10, 70}, {0.5, 40, kPx1280, 270, 10, 2, 70});
}

}  // namespace coalesce::allocation

#endif  // COALESCE_TESTS_ALLOCATION_REN2021_TABLE1_H_
