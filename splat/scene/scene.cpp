#include "splat/scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/ranges.h>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "mesh/io/assimp_file.hpp"
#include "mesh/io/capture_cameras.hpp"
#include "mesh/io/gltf.hpp"
#include "mesh/io/model_parts.hpp"
#include "splat/scene/json_reader.hpp"
#include "splat/scene/model_scene.hpp"

namespace splat {

namespace fs = std::filesystem;

void apply_override(nlohmann::json& scene, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) usage_error("--set", "'{}' is not PATH=VALUE", assignment);
  std::string pointer;
  std::vector<std::string> parts;
  std::stringstream path(assignment.substr(0, eq));
  for (std::string part; std::getline(path, part, '.');) {
    if (part.empty()) usage_error("--set", "empty component in '{}'", assignment.substr(0, eq));
    if (part.find_first_of("/~") != std::string::npos)
      usage_error("--set", "'{}': a path component may not hold '/' or '~'", assignment.substr(0, eq));
    pointer += "/" + part;
    parts.push_back(part);
  }
  // Into an array, only an element that exists: nlohmann would grow the array to any index
  // (found by fuzzing: `objects.2666666644=1` asked for 100 GB).
  const nlohmann::json* node = &scene;
  for (const std::string& part : parts) {
    if (node->is_array()) {
      const bool digits = part.size() <= 9 &&
                          std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; });
      if (!digits || std::stoul(part) >= node->size())
        usage_error("--set", "'{}': '{}' is not an element of an array of {}", assignment, part,
                    node->size());
      node = &(*node)[std::stoul(part)];
    } else if (node->is_object() && node->contains(part)) {
      node = &(*node)[part];
    } else {
      // Made below; but a number below a missing key would make an array of that size.
      const size_t k = static_cast<size_t>(&part - parts.data());
      for (size_t j = k; j < parts.size(); ++j)
        if (std::all_of(parts[j].begin(), parts[j].end(), [](char c) { return c >= '0' && c <= '9'; }))
          usage_error("--set", "'{}': '{}' indexes an array that does not exist", assignment, parts[j]);
      break;
    }
  }
  const std::string text = assignment.substr(eq + 1);
  nlohmann::json value = nlohmann::json::parse(text, nullptr, false);
  if (value.is_discarded()) value = text;
  try {
    const nlohmann::json::json_pointer ptr(pointer);
    // Missing objects on the way are made (a misspelt key still fails at parse: nothing reads
    // it); a missing array element, or an index into something missing, is an error.
    for (auto parent = ptr.parent_pointer(); !parent.empty() && !scene.contains(parent);
         parent = parent.parent_pointer()) {
      const std::string key = parent.back();
      if (!key.empty() && std::all_of(key.begin(), key.end(), [](char c) { return c >= '0' && c <= '9'; }))
        usage_error("--set", "'{}': '{}' does not exist in the scene", assignment, parent.to_string());
    }
    scene[ptr] = value;
  } catch (const nlohmann::json::exception& e) {
    usage_error("--set", "'{}': {}", assignment, e.what());
  }
}

namespace {

// A render policy's key: one of its names (render_policies.hpp), read as its enum.
template <class E>
E policy(JsonReader& re, const std::string& key, E fallback) {
  const auto& names = policies::Names<E>::names;
  const std::string name =
      re.choice(key, to_string(fallback), std::vector<std::string>(names.begin(), names.end()));
  return parse_policy<E>(name, re.where(key));
}

std::string resolve(const std::string& file, const std::string& scene_file) {
  fs::path p(file);
  if (p.is_absolute()) return p.string();
  return (fs::path(scene_file).parent_path() / p).lexically_normal().string();
}

// A registry SPEC from an object of the form {"<kind>": name, params...}.
Spec spec_from(JsonReader& r, const std::string& kind) {
  Spec s;
  s.name = r.text(kind, "");
  s.where = r.where();
  for (const auto& [key, v] : r.value().items()) {
    if (key == kind) continue;
    r.mark(key);
    s.values[key] = v;
  }
  return s;
}

// `address`: one mode for both axes, or [s, t].
Addressing parse_object_address(JsonReader& r) {
  if (!r.has("address")) return Addressing(Address::wrap);
  r.mark("address");
  const nlohmann::json& v = r.value()["address"];
  const std::string where = r.where("address");
  auto mode = [](const nlohmann::json& x, const std::string& at) {
    for (const Address a : {Address::border, Address::clamp, Address::wrap, Address::mirror})
      if (x.is_string() && x.get<std::string>() == to_string(a)) return a;
    input_error(at, "{} is not an address mode (border, clamp, wrap, mirror)", x.dump());
  };
  if (!v.is_array()) return Addressing(mode(v, where));
  if (v.size() != 2) input_error(where, "[s, t]: two address modes, not {}", v.size());
  return {mode(v[0], where + "/0"), mode(v[1], where + "/1")};
}

// `key`: {"file": ...}, an object of its own file; the keys `refused` belong to textured meshes.
ObjectFile parse_object_file(JsonReader& r, const char* key, std::initializer_list<const char*> refused,
                             const char* carries, const char* required, const std::string& file) {
  for (const char* k : refused)
    if (r.has(k)) input_error(r.where(k), "a {} object has no {}: {}", key, k, carries);
  JsonReader c = r.child(key);
  r.mark(key);
  ObjectFile o;
  o.given = true;
  o.where = c.where();
  o.file = resolve(c.text("file", ""), file);
  if (c.text("file", "").empty()) input_error(c.where("file"), "required: {}", required);
  c.finish();
  return o;
}

ObjectDesc parse_object(JsonReader r, const std::string& file) {
  ObjectDesc o;
  o.where = r.where();
  // Gaussians carry their colours (spherical harmonics) and shapes, a cloud its colours and its
  // surfels' frames: nothing to texture or unwrap.
  if (r.has("gaussians"))
    o.gaussians = parse_object_file(r, "gaussians", {"mesh", "points", "uv", "texture", "address"},
                                    "its Gaussians carry their colours",
                                    "the Gaussians' file (a 3DGS .ply or a .splat)", file);
  if (r.has("points"))
    o.points = parse_object_file(r, "points", {"mesh", "uv", "texture", "address"},
                                 "its surfels carry their colors", "the cloud's file (.ply or .xyz)", file);
  if (!o.points.given && !o.gaussians.given) {
    JsonReader m = r.child("mesh");
    r.mark("mesh");
    o.mesh.where = m.where();
    if (m.has("file") == m.has("shape")) input_error(m.where(), "give exactly one of \"file\" and \"shape\"");
    if (m.has("file")) {
      o.mesh.is_file = true;
      o.mesh.file = resolve(m.text("file", ""), file);
    } else {
      o.mesh.shape = spec_from(m, "shape");
    }
    m.finish();
  }
  if (r.has("transform")) {
    JsonReader t = r.child("transform");
    r.mark("transform");
    o.scale = t.number("scale", 1);
    if (o.scale == 0) input_error(t.where("scale"), "scale must not be 0");
    o.rotate_deg = t.vec3("rotate_deg", Vec3::Zero());
    o.translate = t.vec3("translate", Vec3::Zero());
    t.finish();
  }
  if (o.points.given || o.gaussians.given) {
    r.finish();
    return o;
  }
  if (r.has("uv")) {
    JsonReader u = r.child("uv");
    r.mark("uv");
    const std::string source = u.choice("source", "file", {"file", "planar", "spherical", "cylindrical"});
    o.uv.source = source == "planar"        ? UvSource::planar
                  : source == "spherical"   ? UvSource::spherical
                  : source == "cylindrical" ? UvSource::cylindrical
                                            : UvSource::file;
    const std::string axis = u.choice("axis", "y", {"x", "y", "z"});
    o.uv.axis = axis == "x" ? 0 : axis == "y" ? 1 : 2;
    o.uv.scale = u.vec2("scale", Vec2(1, 1));
    o.uv.offset = u.vec2("offset", Vec2(0, 0));
    u.finish();
  }
  if (!r.has("texture")) {
    if (!o.mesh.is_file) input_error(r.where("texture"), "required: a shape has no materials of its own");
    o.texture.from_mesh = true;
    o.texture.where = r.where("texture");
  } else {
    JsonReader t = r.child("texture");
    r.mark("texture");
    o.texture.where = t.where();
    if (t.has("file") == t.has("procedural"))
      input_error(t.where(), "give exactly one of \"file\" and \"procedural\"");
    if (t.has("file")) {
      o.texture.is_file = true;
      o.texture.file = resolve(t.text("file", ""), file);
      o.texture.colorspace =
          parse_colorspace(t.choice("colorspace", "auto", {"auto", "linear", "srgb"}), t.where());
      t.finish();
    } else {
      o.texture.procedural = spec_from(t, "procedural");  // its parameters are checked by the registry
    }
  }
  o.address_given = r.has("address");
  o.address = parse_object_address(r);
  r.finish();
  return o;
}

}  // namespace

Scene parse_scene(const nlohmann::json& json, const std::string& file) {
  Scene s;
  s.file = file;
  JsonReader root(json, file, "");
  if (root.integer("version", 1, 0, 1000) != 1) input_error(root.where("version"), "only version 1 is known");
  if (root.has("camera")) {
    JsonReader c = root.child("camera");
    root.mark("camera");
    CameraSpec& cam = s.camera;
    double aspect = 0;                // a glTF camera's width / height
    Eigen::Vector2d from_size(1, 1);  // a capture camera's own image size
    if (c.has("from")) {
      // A glTF file's camera node (its index in the default scene's node order), or a 3DGS
      // capture's training camera (cameras.json: by index, or by img_name as "name"), which the
      // other keys given beside it override; a glTF camera's aspect ratio, if it has one, sets
      // the width, a capture camera's own size is its image's.
      const std::string from = resolve(c.text("from", ""), file);
      const std::string ext = lower_extension(from);
      const int index = c.integer("index", 0, 0, 1 << 20);
      if (ext == ".json") {
        cam = read_capture_camera(from, index, c.text("name", "")).spec;
        from_size = {cam.width, cam.height};
      } else {
        if (!is_part_model(from))
          input_error(c.where("from"),
                      "a model with a camera (glTF 2.0, or a format Assimp reads), or a 3DGS cameras.json");
        const ModelCamera g = load_model_camera(from, index);
        cam.eye = g.eye, cam.target = g.target, cam.up = g.up, cam.fov_y_deg = g.fov_y_deg, cam.near = g.near;
        aspect = g.aspect;
      }
    } else if (c.has("index") || c.has("name")) {
      input_error(c.where(c.has("index") ? "index" : "name"),
                  "a camera chosen by {} needs camera.from: a 3DGS cameras.json, or a model with cameras "
                  "(this camera is eye, target and fov_y_deg)",
                  c.has("index") ? "index" : "name");
    }
    cam.eye = c.vec3("eye", cam.eye);
    cam.target = c.vec3("target", cam.target);
    cam.up = c.vec3("up", cam.up);
    cam.fov_y_deg = c.number("fov_y_deg", cam.fov_y_deg);
    cam.width = c.integer("width", cam.width, 1, kMaxImageSide);
    cam.height = c.integer("height", cam.height, 1, kMaxImageSide);
    if (aspect > 0 && !c.has("width"))
      cam.width = std::clamp(static_cast<int>(std::lround(cam.height * aspect)), 1, kMaxImageSide);
    cam.near = c.number("near", cam.near);
    // A capture camera's focal lengths are its image's: at another size given here they scale with
    // it (the same view, more or fewer pixels), and a fov_y_deg given here replaces them.
    if (c.has("fov_y_deg")) cam.fx = cam.fy = 0;
    if (cam.fx > 0) cam.fx *= static_cast<double>(cam.width) / from_size.x();
    if (cam.fy > 0) cam.fy *= static_cast<double>(cam.height) / from_size.y();
    // Intrinsics in pixels (CameraSpec): each overrides what fov_y_deg and the image's centre give.
    cam.fx = c.number("fx", cam.fx), cam.fy = c.number("fy", cam.fy);
    cam.cx = c.has("cx") ? c.number("cx", 0) : cam.cx, cam.cy = c.has("cy") ? c.number("cy", 0) : cam.cy;
    c.finish();
    Camera(cam, c.where());  // validates
  }
  s.background = root.vec3("background", s.background);
  if (root.has("shading")) {
    JsonReader sh = root.child("shading");
    root.mark("shading");
    s.shading.model = sh.choice("model", s.shading.model, {"none", "lambert", "phong"});
    s.shading.light_dir = sh.vec3("light_dir", s.shading.light_dir);
    if (!(s.shading.light_dir.norm() > 0)) input_error(sh.where("light_dir"), "must not be zero");
    s.shading.ambient = sh.number("ambient", s.shading.ambient);
    s.shading.specular = sh.number("specular", s.shading.specular);
    s.shading.shininess = sh.number("shininess", s.shading.shininess);
    sh.finish();
  }
  if (root.has("render")) {
    JsonReader re = root.child("render");
    root.mark("render");
    s.render.mapping =
        parse_mapping(re.choice("mapping", to_string(s.render.mapping), {"forward", "backward"}), "");
    s.render.filter = re.text("filter", s.render.filter);
    s.render.filter_where = re.where("filter");
    s.render.visibility = policy(re, "visibility", s.render.visibility);
    s.render.normalization = policy(re, "normalization", s.render.normalization);
    s.render.depth_tolerance = re.number("depth_tolerance", s.render.depth_tolerance);
    if (!(s.render.depth_tolerance >= 0 && s.render.depth_tolerance < 1))
      input_error(re.where("depth_tolerance"), "must be in [0, 1), got {}", s.render.depth_tolerance);
    s.render.min_weight = re.number("min_weight", s.render.min_weight);
    if (!(s.render.min_weight > 0 && s.render.min_weight < 1))
      input_error(re.where("min_weight"), "must be in (0, 1), got {}", s.render.min_weight);
    s.render.splat_support = policy(re, "splat_support", s.render.splat_support);
    s.render.forward_levels = policy(re, "forward_levels", s.render.forward_levels);
    s.render.lod_footprint = re.number("lod_footprint", s.render.lod_footprint);
    if (!(s.render.lod_footprint >= 0 && s.render.lod_footprint <= 1e6))
      input_error(re.where("lod_footprint"),
                  "must be in [0, 1e6] (0: the filter's max_footprint / 2), got {}", s.render.lod_footprint);
    s.render.gaussian_filter = re.text("gaussian_filter", s.render.gaussian_filter);
    s.render.gaussian_filter_where = re.where("gaussian_filter");
    s.render.gaussian_model = policy(re, "gaussian_model", s.render.gaussian_model);
    re.finish();
  }
  if (s.render.filter_where.empty()) s.render.filter_where = file + ":/render/filter";
  if (s.render.gaussian_filter_where.empty())
    s.render.gaussian_filter_where = file + ":/render/gaussian_filter";
  for (JsonReader& o : root.array_of_objects("objects")) s.objects.push_back(parse_object(o, file));
  root.mark("objects");
  if (s.objects.empty()) input_error(root.where("objects"), "a scene needs at least one object");
  for (const ObjectDesc& o : s.objects)
    if (o.gaussians.given != s.objects[0].gaussians.given)
      input_error(o.where,
                  "a scene of Gaussian splats holds Gaussian objects alone (they are composited, not "
                  "depth-tested against meshes or surfels)");
  root.finish();
  return s;
}

namespace {

nlohmann::json parse_json_text(const std::string& text, const std::string& path) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::out_of_range&) {
    // A number too large for a double (406): the parser gives no offset.
    input_error(path, "malformed JSON: a number is out of range");
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the offset of the error: report it as line and column.
    size_t line = 1, col = 1;
    for (size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n')
        ++line, col = 1;
      else
        ++col;
    }
    input_error(fmt::format("{}:{}:{}", path, line, col), "malformed JSON");
  }
}

// The scene of `json` (the overrides already applied to it), a value an override put there
// blamed on the override, not on the file.
Scene parse_overridden(const nlohmann::json& json, const std::string& path,
                       const std::vector<std::string>& overrides) {
  try {
    return parse_scene(json, path);
  } catch (const InputError& e) {
    const std::string prefix = path + ":";
    if (e.where().rfind(prefix, 0) != 0) throw;
    const std::string pointer = e.where().substr(prefix.size());
    for (auto o = overrides.rbegin(); o != overrides.rend(); ++o) {
      std::string set = "/" + o->substr(0, o->find('='));
      std::replace(set.begin(), set.end(), '.', '/');
      if (pointer == set || pointer.rfind(set + "/", 0) == 0) {
        const std::string what = std::string(e.what()).substr(e.where().size() + 2);
        const std::string where = fmt::format("--set {}", *o);
        if (dynamic_cast<const UsageError*>(&e)) throw UsageError(where, what);
        throw InputError(where, what);
      }
    }
    throw;
  }
}

std::string read_text(const std::string& path) {
  require_readable_file(path);
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

// Assimp's extensions less those splat's own readers take.
std::vector<std::string> assimp_only_extensions() {
  std::vector<std::string> out;
  for (const std::string& e : assimp_extensions())
    if (!is_own_reader_extension("." + e) && !is_gltf_file("x." + e)) out.push_back(e);
  return out;
}

// A scene file's JSON, or the scene that frames a model file (model_scene.hpp).
nlohmann::json scene_json_of_file(const std::string& path, bool say) {
  if (is_model_file(path)) return model_scene_json(path, say);
  const std::string text = read_text(path);
  // A scene is JSON whatever its name; a file of another kind is not told "malformed JSON".
  const std::string ext = lower_extension(path);
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (ext != ".json" && (first == std::string::npos || text[first] != '{'))
    input_error(path,
                "neither a scene (JSON) nor a model splat reads: OBJ, PLY, OFF, STL, OM, glTF 2.0 (.gltf, "
                ".glb), XYZ points, Gaussian splats (3DGS .ply, .splat), and through Assimp {}",
                fmt::join(assimp_only_extensions(), " "));
  return parse_json_text(text, path);
}

SceneDocument parse_scene_document(const std::string& text, const std::string& path,
                                   const std::vector<std::string>& overrides) {
  SceneDocument d;
  d.json = parse_json_text(text, path);
  for (const std::string& o : overrides) apply_override(d.json, o);
  d.scene = parse_overridden(d.json, path, overrides);
  return d;
}

SceneDocument read_scene_document(const std::string& path, const std::vector<std::string>& overrides) {
  SceneDocument d;
  d.json = scene_json_of_file(path, true);
  for (const std::string& o : overrides) apply_override(d.json, o);
  d.scene = parse_overridden(d.json, path, overrides);
  return d;
}

Scene parse_scene_text(const std::string& text, const std::string& path,
                       const std::vector<std::string>& overrides) {
  return parse_scene_document(text, path, overrides).scene;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  return read_scene_document(path, overrides).scene;
}

}  // namespace splat
