#include "splat/render/crop_window.hpp"

namespace splat {

void crop_to_window(SceneRender& r, const PixelWindow& w, int width, int height) {
  r.color = r.color.cropped(w);
  r.depth = cropped(r.depth, w, width);
  r.normal = cropped(r.normal, w, width);
  r.weight = cropped(r.weight, w, width);
  r.count = cropped(r.count, w, width);
  r.landed = cropped(r.landed, w, width);
  r.guarded = cropped(r.guarded, w, width);
  r.stats["window"] = {w.x0, w.y0, w.x1, w.y1};
  r.stats["image_size"] = {width, height};
  r.stats["size"] = {w.width(), w.height()};
}

}  // namespace splat
