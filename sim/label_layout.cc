#include "sim/label_layout.h"

#include <algorithm>
#include <array>
#include <climits>

namespace coalesce::sim {

long OverlapArea(const PixelBox& a, const PixelBox& b) {
  const long w = std::min(a.x1, b.x1) - std::max(a.x0, b.x0);
  const long h = std::min(a.y1, b.y1) - std::max(a.y0, b.y0);
  return w > 0 && h > 0 ? w * h : 0;
}

LabelLayout::LabelLayout(PixelBox bounds) : bounds_(bounds) {
  columns_ = std::max(1, (bounds.x1 + kCell - 1) / kCell);
  rows_ = std::max(1, (bounds.y1 + kCell - 1) / kCell);
  cells_.resize(static_cast<std::size_t>(columns_) * rows_);
}

void LabelLayout::Insert(const PixelBox& box, int weight) {
  if (box.Width() <= 0 || box.Height() <= 0) return;
  const int index = static_cast<int>(entries_.size());
  entries_.push_back({box, weight});
  seen_.push_back(0);
  const int c0 = std::clamp(box.x0 / kCell, 0, columns_ - 1), c1 = std::clamp((box.x1 - 1) / kCell, 0, columns_ - 1);
  const int r0 = std::clamp(box.y0 / kCell, 0, rows_ - 1), r1 = std::clamp((box.y1 - 1) / kCell, 0, rows_ - 1);
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) cells_[static_cast<std::size_t>(r) * columns_ + c].push_back(index);
  }
}

void LabelLayout::AddObstacle(const PixelBox& box) { Insert(box, 4); }

PixelBox LabelLayout::Inside(PixelBox b) const {
  const int w = b.Width(), h = b.Height();
  // A label wider than the bounds keeps its left end visible.
  const int x = std::max(bounds_.x0, std::min(b.x0, bounds_.x1 - w));
  const int y = std::max(bounds_.y0, std::min(b.y0, bounds_.y1 - h));
  return {x, y, x + w, y + h};
}

long LabelLayout::Cost(const PixelBox& b) const {
  long cost = 0;
  ++query_;
  const int c0 = std::clamp(b.x0 / kCell, 0, columns_ - 1), c1 = std::clamp((b.x1 - 1) / kCell, 0, columns_ - 1);
  const int r0 = std::clamp(b.y0 / kCell, 0, rows_ - 1), r1 = std::clamp((b.y1 - 1) / kCell, 0, rows_ - 1);
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      for (int i : cells_[static_cast<std::size_t>(r) * columns_ + c]) {
        if (seen_[i] == query_) continue;
        seen_[i] = query_;
        cost += entries_[i].weight * OverlapArea(b, entries_[i].box);
      }
    }
  }
  return cost;
}

PixelBox LabelLayout::Place(const PixelBox& anchor, int width, int height) {
  const int cx = (anchor.x0 + anchor.x1) / 2, cy = (anchor.y0 + anchor.y1) / 2;
  PixelBox best{};
  long best_cost = LONG_MAX;
  // Beside the anchor first (up-right reads most naturally), then above and
  // below, then the same twice as far out.
  for (int gap : {2, 10, 22}) {
    const std::array<std::array<int, 2>, 8> corners = {{
        {anchor.x1 + gap, anchor.y0 - height},
        {anchor.x1 + gap, cy - height / 2},
        {anchor.x1 + gap, anchor.y1},
        {anchor.x0 - gap - width, anchor.y0 - height},
        {anchor.x0 - gap - width, cy - height / 2},
        {anchor.x0 - gap - width, anchor.y1},
        {cx - width / 2, anchor.y0 - gap - height},
        {cx - width / 2, anchor.y1 + gap},
    }};
    for (const auto& c : corners) {
      const PixelBox b = Inside({c[0], c[1], c[0] + width, c[1] + height});
      const long cost = Cost(b);
      if (cost < best_cost) {
        best = b;
        best_cost = cost;
      }
      if (cost == 0) break;
    }
    if (best_cost == 0) break;
  }
  placed_.push_back(best);
  Insert(best, 1);
  return best;
}

PixelBox LabelLayout::Fix(int x, int y, int width, int height) {
  const PixelBox b = Inside({x, y, x + width, y + height});
  placed_.push_back(b);
  Insert(b, 1);
  return b;
}

}  // namespace coalesce::sim
