/// glTF 2.0: .gltf with embedded (base64) and external buffers, .glb; the node hierarchy's
/// transforms, TEXCOORD_0 with KHR_texture_transform, baseColorTexture times baseColorFactor,
/// the sampler's wrap; both mappings; bad files refused with one located line.

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/base/error.hpp"
#include "core/image/image_io.hpp"
#include "helpers.hpp"
#include "mesh/io/gltf.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/scene/model_scene.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

namespace {

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t n = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 2]);
    out += table[n >> 18 & 63], out += table[n >> 12 & 63];
    out += i + 1 < bytes.size() ? table[n >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? table[n & 63] : '=';
  }
  return out;
}

template <class T>
void append(std::string& bytes, const std::vector<T>& values) {
  bytes.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

// A 2 x 1 quad in the x-z plane, child of a node moved by +0.5 in x, with UVs covering [0, 1]^2
// (glTF's v down), green by its baseColorFactor or, with `texture`, a 2 x 1 red | blue PNG
// under a sampler of `wrap`. The buffer's bytes are returned in `bin`.
nlohmann::json quad(const std::string& d, bool texture, int wrap, std::string& bin) {
  bin.clear();
  append(bin, std::vector<float>{-1, 0, -0.5f, 1, 0, -0.5f, 1, 0, 0.5f, -1, 0, 0.5f});  // 48 bytes
  append(bin, std::vector<float>{0, 0, 1, 0, 1, 1, 0, 1});                              // 32
  append(bin, std::vector<uint16_t>{0, 3, 2, 0, 2, 1});                                 // 12
  nlohmann::json g = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"translation", {0.5, 0, 0}}, {"children", {1}}}, {{"mesh", 0}}}},
      {"meshes",
       {{{"primitives",
          {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}, {"indices", 2}, {"material", 0}}}}}}},
      {"accessors",
       {{{"bufferView", 0},
         {"componentType", 5126},
         {"count", 4},
         {"type", "VEC3"},
         {"min", {-1, 0, -0.5}},
         {"max", {1, 0, 0.5}}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}},
        {{"bufferView", 2}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}},
        {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 32}},
        {{"buffer", 0}, {"byteOffset", 80}, {"byteLength", 12}}}},
      {"buffers", {{{"byteLength", 92}}}},
      {"materials", {{{"pbrMetallicRoughness", {{"baseColorFactor", {0, 1, 0, 1}}}}}}}};
  if (texture) {
    Image rb(2, 1);
    rb.at(0, 0) = {1, 0, 0, 1}, rb.at(1, 0) = {0, 0, 1, 1};
    write_image(d + "/rb.png", rb, {});
    g["materials"][0]["pbrMetallicRoughness"] = {{"baseColorTexture", {{"index", 0}}}};
    g["textures"] = {{{"source", 0}, {"sampler", 0}}};
    g["images"] = {{{"uri", "rb.png"}}};
    g["samplers"] = {{{"wrapS", wrap}, {"wrapT", wrap}}};
  }
  return g;
}

std::string write_gltf(const std::string& path, nlohmann::json g, const std::string& bin,
                       const std::string& uri) {
  g["buffers"][0]["uri"] = uri.empty() ? "data:application/octet-stream;base64," + base64(bin) : uri;
  std::ofstream(path) << g.dump(1);
  return path;
}

std::string write_glb(const std::string& path, nlohmann::json g, std::string bin) {
  std::string json = g.dump();
  while (json.size() % 4) json += ' ';
  while (bin.size() % 4) bin += '\0';
  auto u32 = [](std::string& s, uint32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); };
  std::string out;
  u32(out, 0x46546C67), u32(out, 2), u32(out, static_cast<uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  u32(out, static_cast<uint32_t>(json.size())), u32(out, 0x4E4F534A), out += json;
  u32(out, static_cast<uint32_t>(bin.size())), u32(out, 0x004E4942), out += bin;
  std::ofstream(path, std::ios::binary) << out;
  return path;
}

SceneRender render(const std::string& file, Mapping mapping) {
  const std::string scene = fmt::format(R"({{
    "camera": {{"eye": [0.5, 2.4, 0], "target": [0.5, 0, 0], "up": [0, 0, -1], "fov_y_deg": 45, "width": 64,
               "height": 48}},
    "shading": {{"model": "none"}}, "objects": [{{"mesh": {{"file": "{}"}}}}]}})",
                                        file);
  SceneRenderOptions o;
  o.quiet = true;
  return render_scene(parse_scene_text(scene, file + ".json"), mapping, o);
}

}  // namespace

TEST_CASE("glTF: embedded, external and binary buffers give the same part, moved by its nodes") {
  const std::string d = test::temp_folder("gltf");
  std::string bin;
  const nlohmann::json g = quad(d, false, 10497, bin);
  std::ofstream(d + "/quad.bin", std::ios::binary) << bin;
  for (const std::string& file :
       {write_gltf(d + "/embedded.gltf", g, bin, ""), write_gltf(d + "/external.gltf", g, bin, "quad.bin"),
        write_glb(d + "/quad.glb", g, bin)}) {
    CAPTURE(file);
    const std::vector<ModelPart> parts = load_gltf(file);
    REQUIRE(parts.size() == 1);
    const TriangleMesh& m = parts[0].mesh;
    REQUIRE(m.face_count() == 2);
    REQUIRE(m.has_uvs());
    for (size_t f = 0; f < 2; ++f)
      for (int k = 0; k < 3; ++k) {
        const Vec3 p = m.corner(f, k);
        CHECK(p.x() - 0.5 == doctest::Approx(m.uvs[f][k].x() * 2 - 1));  // the parent node's +0.5
        CHECK(m.uvs[f][k].y() == doctest::Approx(0.5 - p.z()));          // v flipped to splat's
      }
    CHECK(parts[0].base_color.at(0, 0).g == 1.0f);  // baseColorFactor alone
    CHECK(parts[0].base_color.at(0, 0).r == 0.0f);
    // The kept reader (tinygltf) and Assimp's glTF 2.0 importer agree (docs/models.md).
    test::check_assimp_agrees({&m}, file);
  }
}

TEST_CASE("glTF base colour texture with its sampler, KHR_texture_transform, in both mappings") {
  const std::string d = test::temp_folder("gltf-render");
  std::string bin;
  nlohmann::json g = quad(d, true, 33071, bin);  // CLAMP_TO_EDGE
  const std::string file = write_gltf(d + "/rb.gltf", g, bin, "");
  const std::vector<ModelPart> parts = load_gltf(file);
  REQUIRE(parts.size() == 1);
  CHECK(parts[0].address == Address::clamp);
  for (const Mapping mapping : {Mapping::backward, Mapping::forward}) {
    CAPTURE(to_string(mapping));
    const SceneRender r = render(file, mapping);
    // The quad fills x 8..56 (24 px a unit); its left half reads the red texel, its right the blue.
    CHECK(r.color.at(14, 24).r > 0.95f);
    CHECK(r.color.at(14, 24).b < 0.05f);
    CHECK(r.color.at(50, 24).b > 0.95f);
    CHECK(r.color.at(50, 24).r < 0.05f);
  }
  // A transform that mirrors u (offset 1, scale -1) swaps the halves.
  g["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {
      {"KHR_texture_transform", {{"offset", {1, 0}}, {"scale", {-1, 1}}}}};
  g["extensionsUsed"] = {"KHR_texture_transform"};
  const SceneRender mirrored = render(write_gltf(d + "/mirrored.gltf", g, bin, ""), Mapping::backward);
  CHECK(mirrored.color.at(14, 24).b > 0.95f);
  CHECK(mirrored.color.at(50, 24).r > 0.95f);
}

TEST_CASE("a glTF sampler mirrored along s and clamped along t, as Khronos's BoxTextured has it") {
  const std::string d = test::temp_folder("gltf-mirror");
  std::string bin;
  nlohmann::json g = quad(d, true, 33071, bin);
  g["samplers"][0] = {{"wrapS", 33648}, {"wrapT", 33071}};  // MIRRORED_REPEAT, CLAMP_TO_EDGE
  // u runs 0 to 2 across the quad: its right half is the texture's mirrored copy.
  std::string wide = bin;
  const std::vector<float> uv = {0, 0, 2, 0, 2, 1, 0, 1};
  std::memcpy(&wide[48], uv.data(), 32);
  const std::string file = write_gltf(d + "/mirror.gltf", g, wide, "");
  REQUIRE(load_gltf(file)[0].address == Addressing(Address::mirror, Address::clamp));
  // The same quad with the same image and the modes given by hand in the scene.
  const std::string by_hand = fmt::format(R"({{
    "camera": {{"eye": [0.5, 2.4, 0], "target": [0.5, 0, 0], "up": [0, 0, -1], "fov_y_deg": 45, "width": 64,
               "height": 48}},
    "shading": {{"model": "none"}},
    "objects": [{{"mesh": {{"file": "{}"}}, "texture": {{"file": "{}/rb.png"}}, "address": ["mirror", "clamp"]}}]}})",
                                          file, d);
  SceneRenderOptions o;
  o.quiet = true;
  for (const Mapping mapping : {Mapping::backward, Mapping::forward}) {
    CAPTURE(to_string(mapping));
    const SceneRender r = render(file, mapping);
    // u = 0.25, 0.75, 1.25, 1.75 at x = 14, 26, 38, 50: red, blue, then blue, red (wrap: red, blue)
    CHECK(r.color.at(14, 24).r > 0.95f);
    CHECK(r.color.at(26, 24).b > 0.95f);
    CHECK(r.color.at(38, 24).b > 0.95f);
    CHECK(r.color.at(50, 24).r > 0.95f);
    const SceneRender h = render_scene(parse_scene_text(by_hand, d + "/by-hand.json"), mapping, o);
    REQUIRE(h.color.pixel_count() == r.color.pixel_count());
    CHECK(std::memcmp(h.color.data(), r.color.data(), r.color.pixel_count() * sizeof(Rgba)) == 0);
    // A scene's `address` beside the file's own material replaces its sampler: wrap repeats red, blue.
    const std::string wrapped = fmt::format(R"({{
      "camera": {{"eye": [0.5, 2.4, 0], "target": [0.5, 0, 0], "up": [0, 0, -1], "fov_y_deg": 45, "width": 64,
                 "height": 48}},
      "shading": {{"model": "none"}}, "objects": [{{"mesh": {{"file": "{}"}}, "address": "wrap"}}]}})",
                                            file);
    const SceneRender w = render_scene(parse_scene_text(wrapped, d + "/wrapped.json"), mapping, o);
    CHECK(w.color.at(38, 24).r > 0.95f);
    CHECK(w.color.at(50, 24).b > 0.95f);
  }
}

TEST_CASE("glTF triangle strips and fans render the same bytes as their triangles listed") {
  const std::string d = test::temp_folder("gltf-strips");
  std::string bin;
  const nlohmann::json textured = quad(d, true, 33071, bin);
  const std::string vertices = bin.substr(0, 80);  // positions and UVs; the indices follow
  // The quad's corners 0 1 2 3 (see quad()): a strip 0 3 1 2 is (0 3 1) (3 2 1), a fan 0 3 2 1 is
  // (3 2 0) (2 1 0), in the specification's order; each against the same triangles listed.
  auto file = [&](const std::string& name, int mode, const std::vector<uint16_t>& indices) {
    nlohmann::json g = textured;
    std::string b = vertices;
    append(b, indices);
    g["meshes"][0]["primitives"][0]["mode"] = mode;
    g["accessors"][2]["count"] = indices.size();
    g["bufferViews"][2]["byteLength"] = 2 * indices.size();
    g["buffers"][0]["byteLength"] = b.size();
    return write_gltf(d + "/" + name + ".gltf", g, b, "");
  };
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {file("strip", 5, {0, 3, 1, 2}), file("strip-listed", 4, {0, 3, 1, 3, 2, 1})},
      {file("fan", 6, {0, 3, 2, 1}), file("fan-listed", 4, {3, 2, 0, 2, 1, 0})}};
  for (const auto& [packed, listed] : pairs) {
    CAPTURE(packed);
    REQUIRE(load_gltf(packed)[0].mesh.face_count() == 2);
    for (const Mapping mapping : {Mapping::backward, Mapping::forward}) {
      const SceneRender a = render(packed, mapping), b = render(listed, mapping);
      REQUIRE(a.color.pixel_count() == b.color.pixel_count());
      CHECK(std::memcmp(a.color.data(), b.color.data(), a.color.pixel_count() * sizeof(Rgba)) == 0);
      CHECK(a.color.at(14, 24).r > 0.95f);  // the quad is there: its red half
      CHECK(a.color.at(50, 24).b > 0.95f);
    }
  }
}

TEST_CASE("a glTF camera node renders what the file says: the quad's halves at their pixels") {
  const std::string d = test::temp_folder("gltf-camera");
  std::string bin;
  nlohmann::json g = quad(d, true, 33071, bin);
  // The camera of render() above, as a node: at (0.5, 2.4, 0), turned -90 degrees about x so its
  // -z looks down -y with its +y along -z; 45 degrees of vertical field of view, 4:3.
  const double h = std::sqrt(0.5);
  g["scenes"][0]["nodes"] = {0, 2};
  g["nodes"].push_back({{"camera", 0}, {"translation", {0.5, 2.4, 0}}, {"rotation", {-h, 0, 0, h}}});
  g["cameras"] = {
      {{"type", "perspective"},
       {"perspective",
        {{"yfov", 45 * 3.14159265358979323846 / 180}, {"aspectRatio", 64.0 / 48}, {"znear", 0.01}}}}};
  const std::string file = write_gltf(d + "/camera.gltf", g, bin, "");
  CHECK(gltf_camera_count(file) == 1);
  const ModelCamera c = load_gltf_camera(file, 0);
  CHECK(c.eye.isApprox(Vec3(0.5, 2.4, 0)));
  CHECK((c.target - c.eye).isApprox(Vec3(0, -1, 0)));
  CHECK(c.up.isApprox(Vec3(0, 0, -1)));
  const std::string scene = fmt::format(
      R"({{"camera": {{"from": "{}", "height": 48}}, "shading": {{"model": "none"}},
          "objects": [{{"mesh": {{"file": "{}"}}}}]}})",
      file, file);
  SceneRenderOptions o;
  o.quiet = true;
  const Scene s = parse_scene_text(scene, d + "/s.json");
  CHECK(s.camera.width == 64);  // from the aspect ratio
  for (const Mapping mapping : {Mapping::backward, Mapping::forward}) {
    const SceneRender from_file = render_scene(s, mapping, o), by_hand = render(file, mapping);
    CHECK(from_file.color.at(14, 24).r > 0.95f);  // the red half where render() puts it
    CHECK(from_file.color.at(50, 24).b > 0.95f);  // the blue half
    CHECK(from_file.color.at(2, 2).a == 0.0f);    // and nothing at the corner
    float most = 0;
    for (size_t i = 0; i < by_hand.color.pixel_count(); ++i)
      most = std::max(most, std::abs(by_hand.color.data()[i].r - from_file.color.data()[i].r));
    CHECK(most < 1e-3f);  // the quaternion's rounding only
  }
  // The model alone takes its first camera.
  const nlohmann::json alone = model_scene_json(file, false);
  CHECK(alone["camera"]["from"] == "camera.gltf");
  // An orthographic camera, and one past the count, are refused by name.
  g["cameras"][0] = {{"type", "orthographic"},
                     {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"znear", 0.01}, {"zfar", 10}}}};
  const std::string ortho = write_gltf(d + "/ortho.gltf", g, bin, "");
  CHECK_THROWS_WITH_AS(load_gltf_camera(ortho, 0), doctest::Contains("is orthographic"), InputError);
  CHECK_THROWS_WITH_AS(load_gltf_camera(file, 1), doctest::Contains("no camera 1"), InputError);
}

TEST_CASE("a glTF 1.0 file is refused by name, as .gltf and as .glb") {
  const std::string d = test::temp_folder("gltf-1");
  const nlohmann::json v1 = {{"asset", {{"version", "1.0"}}},
                             {"meshes", {{"box", {{"primitives", nlohmann::json::array()}}}}}};
  const std::string text = d + "/old.gltf";
  std::ofstream(text) << v1.dump();
  // The 1.0 binary container (KHR_binary_glTF): magic, version 1, length, content length, format 0.
  std::string json = v1.dump(), glb;
  auto u32 = [](std::string& s, uint32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); };
  u32(glb, 0x46546C67), u32(glb, 1), u32(glb, static_cast<uint32_t>(20 + json.size()));
  u32(glb, static_cast<uint32_t>(json.size())), u32(glb, 0), glb += json;
  const std::string binary = d + "/old.glb";
  std::ofstream(binary, std::ios::binary) << glb;
  for (const std::string& f : {text, binary}) {
    CAPTURE(f);
    CHECK_THROWS_WITH_AS(load_gltf(f), doctest::Contains((f + ": glTF 1.0: splat reads glTF 2.0").c_str()),
                         InputError);
  }
}

TEST_CASE("bad glTF files: one located line each, never a crash") {
  const std::string d = test::temp_folder("gltf-bad");
  std::string bin;
  const nlohmann::json g = quad(d, false, 10497, bin);
  struct Case {
    const char* name;
    std::function<void(nlohmann::json&)> change;
    std::string uri, says;
  };
  const std::vector<Case> cases = {
      {"missing-bin", [](nlohmann::json&) {}, "nowhere.bin", "not a readable glTF file"},
      {"index-range", [&](nlohmann::json& j) { j["accessors"][2]["count"] = 8; }, "",
       "reach past its buffer view"},
      {"wrong-type", [](nlohmann::json& j) { j["accessors"][0]["type"] = "VEC2"; }, "",
       "has 2 components a value, 3 expected"},
      {"recursive", [](nlohmann::json& j) { j["nodes"][1]["children"] = {0}; }, "", "contains itself"},
      {"lines", [](nlohmann::json& j) { j["meshes"][0]["primitives"][0]["mode"] = 1; }, "",
       "mode 1 (lines) is not a surface"},
      {"no-accessor", [](nlohmann::json& j) { j["meshes"][0]["primitives"][0]["indices"] = 9; }, "",
       "indices accessor out of bounds"},
  };
  write_image(d + "/rb.png", Image(2, 1, Rgba{1, 0, 0, 1}), {});
  for (const Case& c : cases) {
    INFO(std::string(c.name));
    nlohmann::json j = g;
    c.change(j);
    const std::string file = write_gltf(d + "/" + c.name + ".gltf", j, bin, c.uri);
    try {
      load_gltf(file);
      FAIL("no error");
    } catch (const InputError& e) {
      const std::string what = e.what();
      CHECK(what.rfind(file, 0) == 0);
      INFO(what);
      CHECK(what.find(c.says) != std::string::npos);
      CHECK(what.find('\n') == std::string::npos);
    }
  }
  // A NaN position in the buffer.
  std::string nan_bin = bin;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&nan_bin[4], &nan, 4);
  CHECK_THROWS_WITH_AS(load_gltf(write_gltf(d + "/nan.gltf", g, nan_bin, "")),
                       doctest::Contains("is not finite"), InputError);
}

TEST_SUITE_END();
