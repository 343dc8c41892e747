#include "sim/render_view.h"

namespace coalesce::sim {
namespace {

Point3 ReadPoint3(const Node& n) {
  const std::vector<double> v = n.Numbers(0);
  if (v.size() != 3) n.Fail("a point [x, y, z] in metres");
  return {v[0], v[1], v[2]};
}

}  // namespace

const std::vector<std::string>& RenderViewKeys() {
  static const std::vector<std::string> keys = {"view", "camera"};
  return keys;
}

void ReadRenderView(const Node& render, RenderView* view, PerspectiveCamera* camera) {
  if (auto v = render.Find("view")) {
    *view = v->OneOf({"top_down", "perspective"}) == "perspective" ? RenderView::kPerspective
                                                                   : RenderView::kTopDown;
  }
  const auto c = render.Find("camera");
  if (!c) return;
  if (*view != RenderView::kPerspective) c->Fail("no camera without view: perspective");
  if (!c->IsMap()) c->Fail("a map");
  c->CheckKeys({"azimuth", "elevation", "distance", "look_at", "position", "fovy"});
  if (auto v = c->Find("position")) {
    camera->position = ReadPoint3(*v);
    camera->has_position = true;
    for (const char* orbit : {"azimuth", "elevation", "distance"}) {
      if (auto o = c->Find(orbit)) o->Fail("either position or azimuth/elevation/distance, not both");
    }
    if (!c->Find("look_at")) c->Fail("look_at with position (where the camera looks)");
  }
  if (auto v = c->Find("look_at")) {
    camera->look_at = ReadPoint3(*v);
    camera->look_at_given = true;
    if (camera->has_position && camera->look_at.x == camera->position.x &&
        camera->look_at.y == camera->position.y && camera->look_at.z == camera->position.z) {
      v->Fail("a point other than position");
    }
  }
  if (auto v = c->Find("azimuth")) camera->azimuth = v->NumberIn(-360, 360);
  if (auto v = c->Find("elevation")) camera->elevation = v->NumberIn(-89, 89);
  if (auto v = c->Find("distance")) camera->distance = v->NumberIn(0.1, 1000);
  if (auto v = c->Find("fovy")) camera->fovy = v->NumberIn(5, 120);
}

}  // namespace coalesce::sim
