#include "splat/backward/scene_backward.hpp"

#include <tbb/parallel_for.h>

#include "core/base/files.hpp"
#include "core/base/parallel.hpp"
#include "core/base/progress.hpp"
#include "core/filters/filter_registry.hpp"
#include "mesh/raster/raster.hpp"
#include "splat/backward/backward.hpp"
#include "splat/backward/mesh_map.hpp"
#include "splat/scene/scene_objects.hpp"
#include "splat/scene/shading.hpp"
#include "splat/scene/surface_point.hpp"

namespace splat {

SceneRender render_scene_backward(const Scene& scene, const SceneRenderOptions& options) {
  require_meshes_only(scene, "backward mapping");
  Stopwatch total;
  PreparedScene prepared(scene, options.filter_spec, options.filter_where, options.threads, options.window);
  const std::vector<SceneObject>& objects = prepared.objects;
  const std::vector<const TriangleMesh*>& meshes = prepared.meshes;
  const GBuffer& g = prepared.gbuffer;
  std::vector<std::pair<int, int>> sizes;
  for (const SceneObject& o : objects) sizes.emplace_back(o.texture.width(), o.texture.height());
  Stopwatch maps_clock;
  const std::vector<Homography> maps = face_homographies(g, meshes, sizes);
  const double raster_seconds = prepared.raster_seconds + maps_clock.seconds();

  // The frame's pixels alone (a window's, or the whole image's), in the image's coordinates.
  const PixelWindow frame = g.frame;
  const int w = frame.width(), h = frame.height();
  const int threads = resolve_threads(options.threads);
  // The output's pages are faulted in first, on every thread, and timed as a stage of their own:
  // "filter" is then the lookups alone, the figure `splat bench render` sets beside OIIO's.
  // One image of albedo for all objects: object 0's, then each later object's own pixels copied
  // in, and shaded in place, so a render holds one color image (two while a later object runs).
  Stopwatch output_clock;
  Image albedo(w, h, Image::Uninitialized{});
  touch_pages(albedo.data(), albedo.pixel_count() * sizeof(Rgba), threads);
  const double output_seconds = output_clock.seconds();
  Stopwatch filter_clock;
  FilterStats filter_stats;
  {
    Progress progress("render", objects.size() * backward_tiles(frame).size(), options.quiet);
    for (size_t o = 0; o < objects.size(); ++o) {
      // One filter per object: prepare() builds per-texture state (OIIO's texture file).
      auto filter = make_filter(prepared.filter_spec, prepared.filter_where);
      filter->prepare(objects[o].texture);
      const MeshScreenMap map(g, maps, static_cast<int>(o));
      Image later;  // a later object's pixels, copied in below
      if (o > 0) later = Image(w, h, Image::Uninitialized{});
      FilterStats s = render_backward_into(objects[o].texture, map, *filter, o == 0 ? albedo : later, threads,
                                           &progress, frame);
      // The map's invalid pixels are those of other objects or of the background: not a
      // property of the map, and not filtered.
      s.background = s.invalid, s.invalid = 0;
      if (o == 0) {
        filter_stats = s;
        continue;
      }
      filter_stats.merge(s);
      for (size_t i = 0; i < albedo.pixel_count(); ++i)
        if (g.face[i] >= 0 && g.faces[g.face[i]].object == static_cast<int>(o))
          albedo.data()[i] = later.data()[i];
    }
  }
  const double filter_seconds = filter_clock.seconds();

  Stopwatch shade_clock;
  SceneRender out;
  out.color = std::move(albedo);
  // The G-buffer's depth is the render's (+inf where nothing is seen): taken, not copied, now
  // that the filters are done with it.
  out.depth = std::move(prepared.gbuffer.depth);
  // Left unset here and written by the pass below, pixel by pixel on every thread: zeroing it
  // first was a serial first touch of 12 B a pixel.
  out.normal.resize(static_cast<size_t>(w) * h);
  const Rgba background{static_cast<float>(scene.background.x()), static_cast<float>(scene.background.y()),
                        static_cast<float>(scene.background.z()), 0.0f};
  in_arena(threads, [&] {
    tbb::parallel_for(frame.y0, frame.y1, [&](int y) {
      for (int x = frame.x0; x < frame.x1; ++x) {
        const size_t i = g.index(x, y);
        const int32_t f = g.face[i];
        if (f < 0) {
          out.color.data()[i] = background;
          out.normal[i] = Vec3f::Zero();
          continue;
        }
        const ScreenFace& sf = g.faces[f];
        const TriangleMesh& mesh = *meshes[sf.object];
        const SurfacePoint sp =
            surface_point(mesh, sf.face, g.barycentrics(f, Vec2(x + 0.5, y + 0.5)), scene.camera.eye);
        Rgba albedo_here = out.color.data()[i];
        if (mesh.has_colors()) albedo_here = vertex_colored(albedo_here, sp.color);
        Rgba c = shade(albedo_here, sp.normal, sp.to_viewer, scene.shading);
        c.a = 1.0f;
        out.color.data()[i] = c;
        out.normal[i] = sp.normal.cast<float>();
      }
    });
  });
  const double shade_seconds = shade_clock.seconds();

  nlohmann::json per_object = nlohmann::json::array();
  for (const SceneObject& o : objects) per_object.push_back(object_stats(o));
  out.stats = {
      {"mapping", "backward"},
      {"filter", prepared.filter->to_string()},
      {"size", {w, h}},
      {"threads", threads},
      {"pixels", static_cast<uint64_t>(w) * h},
      {"pixels_covered", prepared.raster_stats.pixels},
      {"faces", prepared.raster_stats.faces},
      {"faces_culled",
       {{"behind_near_plane", prepared.raster_stats.behind}, {"edge_on", prepared.raster_stats.edge_on}}},
      {"objects", per_object},
      {"filter_stats", filter_stats.to_json()},
      {"seconds",
       {{"setup", prepared.setup_seconds},
        {"raster", raster_seconds},
        {"output", output_seconds},
        {"filter", filter_seconds},
        {"shade", shade_seconds},
        {"total", total.seconds()}}}};
  return out;
}

}  // namespace splat
