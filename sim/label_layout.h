// Where to put a frame's text so that it covers no body and never leaves
// the image: a greedy placer trying a few positions around each label's
// anchor, in priority order (task labels before robot ids).
#ifndef COALESCE_SIM_LABEL_LAYOUT_H_
#define COALESCE_SIM_LABEL_LAYOUT_H_

#include <vector>

#include "sim/text.h"

namespace coalesce::sim {

class LabelLayout {
 public:
  // Labels stay inside `bounds` (the image, less the legend panel).
  explicit LabelLayout(PixelBox bounds);

  // Something text must not cover (a body's bounding box, a mark).
  void AddObstacle(const PixelBox& box);
  // Places a width x height label beside `anchor` (the box of what it
  // names): the first of the positions beside, above and below it (then
  // farther out) that covers no obstacle and no earlier label, else the one
  // covering least; always moved inside the bounds. Returns its box, which
  // becomes an obstacle for later labels.
  PixelBox Place(const PixelBox& anchor, int width, int height);
  // A label at a fixed position (the time, the scale bar), moved inside the
  // bounds only.
  PixelBox Fix(int x, int y, int width, int height);

  const std::vector<PixelBox>& placed() const { return placed_; }

 private:
  PixelBox Inside(PixelBox b) const;
  // Covered area [px^2]: obstacles count 4x, earlier labels 1x.
  // Boxes outside the bounds fall into the border cells.
  long Cost(const PixelBox& b) const;

  // Boxes are kept in a grid of kCell px buckets so that a candidate is
  // tested against its neighbours only (100 robots: ~20x fewer tests).
  static constexpr int kCell = 32;
  void Insert(const PixelBox& box, int weight);
  struct Entry {
    PixelBox box;
    int weight;  // 4: an obstacle, 1: a label
  };

  PixelBox bounds_;
  std::vector<Entry> entries_;
  std::vector<PixelBox> placed_;
  int columns_ = 1, rows_ = 1;
  std::vector<std::vector<int>> cells_;       // entry indices per cell
  mutable std::vector<unsigned> seen_;        // per entry: the query that last counted it
  mutable unsigned query_ = 0;
};

// Area of the intersection of two boxes [px^2], 0 when apart.
long OverlapArea(const PixelBox& a, const PixelBox& b);

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_LABEL_LAYOUT_H_
