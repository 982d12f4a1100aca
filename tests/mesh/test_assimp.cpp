/// The formats read through Assimp (mesh/io/assimp_file.hpp), one test a family with a file of
/// the test's own making (COLLADA, FBX, 3DS, DirectX .x) and Blender's with a file of Assimp's
/// corpus: the same textured quad, moved by a node's transform, its UVs, its texture (an external
/// PNG found by another case, or embedded), a COLLADA camera; both mappings render it; broken
/// files, a crash inside Assimp, textures not there; the kept readers and Assimp agreeing on the
/// formats both read.

#include <doctest/doctest.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "blend_file.hpp"
#include "core/base/error.hpp"
#include "core/image/color.hpp"
#include "core/image/image_io.hpp"
#include "helpers.hpp"
#include "mesh/io/assimp_file.hpp"
#include "mesh/io/load.hpp"
#include "mesh/io/model_parts.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/scene/scene.hpp"

using namespace splat;
namespace fs = std::filesystem;

TEST_SUITE_BEGIN("unit");

namespace {

// A 4 x 2 PNG: red, green, blue, white along the top row, the same at half value below (sRGB).
void write_texture(const std::string& path) {
  Image im(4, 2, Rgba{0, 0, 0, 1});
  const float top[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  for (int x = 0; x < 4; ++x)
    for (int c = 0; c < 3; ++c) {
      im.at(x, 0)[c] = top[x][c];
      im.at(x, 1)[c] = top[x][c] * srgb_to_linear(128 / 255.0f);
    }
  write_image(path, im, {});
}

// The unit quad (0,0,0) (1,0,0) (1,1,0) (0,1,0) with UVs (0,0) (1,0) (1,1) (0,1), its node moved
// by (2, 0, 0), its material's diffuse texture tex.png, and a camera at (2.5, 0.5, 3) looking down
// -z with a horizontal field of view of 60 degrees at aspect 1.5.
const char* kCollada = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit meter="1" name="meter"/><up_axis>Y_UP</up_axis></asset>
  <library_cameras><camera id="cam" name="cam"><optics><technique_common><perspective>
    <xfov>60</xfov><aspect_ratio>1.5</aspect_ratio><znear>0.1</znear><zfar>100</zfar>
  </perspective></technique_common></optics></camera></library_cameras>
  <library_images><image id="img"><init_from>tex.png</init_from></image></library_images>
  <library_effects><effect id="fx"><profile_COMMON>
    <newparam sid="surf"><surface type="2D"><init_from>img</init_from></surface></newparam>
    <newparam sid="samp"><sampler2D><source>surf</source></sampler2D></newparam>
    <technique sid="common"><lambert><diffuse><texture texture="samp" texcoord="UV0"/></diffuse></lambert></technique>
  </profile_COMMON></effect></library_effects>
  <library_materials><material id="mat" name="mat"><instance_effect url="#fx"/></material></library_materials>
  <library_geometries><geometry id="quad" name="quad"><mesh>
    <source id="pos"><float_array id="pos-a" count="12">0 0 0 1 0 0 1 1 0 0 1 0</float_array>
      <technique_common><accessor source="#pos-a" count="4" stride="3"><param name="X" type="float"/>
      <param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
    <source id="uv"><float_array id="uv-a" count="8">0 0 1 0 1 1 0 1</float_array>
      <technique_common><accessor source="#uv-a" count="4" stride="2"><param name="S" type="float"/>
      <param name="T" type="float"/></accessor></technique_common></source>
    <vertices id="vtx"><input semantic="POSITION" source="#pos"/></vertices>
    <polylist material="m0" count="1"><input semantic="VERTEX" source="#vtx" offset="0"/>
      <input semantic="TEXCOORD" source="#uv" offset="1" set="0"/><vcount>4</vcount><p>0 0 1 1 2 2 3 3</p></polylist>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="scene">
    <node id="n" name="quad"><translate>2 0 0</translate><instance_geometry url="#quad"><bind_material>
      <technique_common><instance_material symbol="m0" target="#mat">
      <bind_vertex_input semantic="UV0" input_semantic="TEXCOORD" input_set="0"/></instance_material>
      </technique_common></bind_material></instance_geometry></node>
    <node id="c" name="camera"><translate>2.5 0.5 3</translate><instance_camera url="#cam"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";

// The same quad in DirectX's text format: its UVs v down (Direct3D's), its frame's matrix row-major
// with the translation in the last row.
const char* kDirectX = R"(xof 0303txt 0032
Frame Quad {
  FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 2.0,0.0,0.0,1.0;; }
  Mesh {
    4;
    0.0;0.0;0.0;,
    1.0;0.0;0.0;,
    1.0;1.0;0.0;,
    0.0;1.0;0.0;;
    1;
    4;0,1,2,3;;
    MeshTextureCoords { 4; 0.0;1.0;, 1.0;1.0;, 1.0;0.0;, 0.0;0.0;; }
    MeshMaterialList { 1; 1; 0;;
      Material { 1.0;1.0;1.0;1.0;; 0.0; 0.0;0.0;0.0;; 0.0;0.0;0.0;;
        TextureFilename { "tex.png"; }
      }
    }
  }
}
)";

// FBX 7.4's ASCII form: the quad as one polygon, its model moved by Lcl Translation, the texture's
// FileName an artist's Windows path and its RelativeFilename beside the file.
const char* kFbx = R"(; FBX 7.4.0 project file
FBXHeaderExtension:  {
	FBXHeaderVersion: 1003
	FBXVersion: 7400
}
GlobalSettings:  {
	Version: 1000
	Properties70:  {
		P: "UpAxis", "int", "Integer", "",1
		P: "UnitScaleFactor", "double", "Number", "",1
	}
}
Objects:  {
	Geometry: 100, "Geometry::quad", "Mesh" {
		Vertices: *12 {
			a: 0,0,0,1,0,0,1,1,0,0,1,0
		}
		PolygonVertexIndex: *4 {
			a: 0,1,2,-4
		}
		GeometryVersion: 124
		LayerElementUV: 0 {
			Version: 101
			Name: "UVMap"
			MappingInformationType: "ByPolygonVertex"
			ReferenceInformationType: "IndexToDirect"
			UV: *8 {
				a: 0,0,1,0,1,1,0,1
			}
			UVIndex: *4 {
				a: 0,1,2,3
			}
		}
		LayerElementMaterial: 0 {
			Version: 101
			MappingInformationType: "AllSame"
			ReferenceInformationType: "IndexToDirect"
			Materials: *1 {
				a: 0
			}
		}
		Layer: 0 {
			Version: 100
			LayerElement:  {
				Type: "LayerElementUV"
				TypedIndex: 0
			}
			LayerElement:  {
				Type: "LayerElementMaterial"
				TypedIndex: 0
			}
		}
	}
	Model: 200, "Model::quad", "Mesh" {
		Version: 232
		Properties70:  {
			P: "Lcl Translation", "Lcl Translation", "", "A",2,0,0
		}
	}
	Material: 300, "Material::mat", "" {
		Version: 102
		ShadingModel: "lambert"
		Properties70:  {
			P: "DiffuseColor", "Color", "", "A",1,1,1
		}
	}
	Texture: 400, "Texture::tex", "" {
		Type: "TextureVideoClip"
		Version: 202
		TextureName: "Texture::tex"
		FileName: "C:\Users\artist\textures\tex.png"
		RelativeFilename: "tex.png"
	}
}
Connections:  {
	C: "OO",100,200
	C: "OO",200,0
	C: "OO",300,200
	C: "OP",400,300, "DiffuseColor"
}
)";

struct Chunk {
  std::string bytes;
  template <class T>
  Chunk& put(T v) {
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
    return *this;
  }
  Chunk& text(const std::string& s) {
    bytes.append(s.c_str(), s.size() + 1);
    return *this;
  }
  Chunk& add(const Chunk& c) {
    bytes += c.bytes;
    return *this;
  }
};

// A 3DS chunk: its id, its length with the 6 bytes of this header, its payload.
Chunk chunk(uint16_t id, const Chunk& payload) {
  Chunk c;
  c.put(id).put(static_cast<uint32_t>(6 + payload.bytes.size())).add(payload);
  return c;
}

// The quad as 3DS writes it (z up, two triangles, no keyframer: the vertices where they are),
// its material's map named "TEX.PNG" as 8.3 names were written, the file being tex.png.
std::string three_ds() {
  Chunk points, uvs, faces, group;
  points.put(uint16_t{4});
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 1.f, 1.f, 0.f, 0.f, 1.f, 0.f}) points.put(v);
  uvs.put(uint16_t{4});
  for (float v : {0.f, 0.f, 1.f, 0.f, 1.f, 1.f, 0.f, 1.f}) uvs.put(v);
  group.text("mat").put(uint16_t{2}).put(uint16_t{0}).put(uint16_t{1});
  faces.put(uint16_t{2});
  for (uint16_t v : {0, 1, 2, 0, 0, 2, 3, 0}) faces.put(v);
  faces.add(chunk(0x4130, group));
  Chunk mesh, object, material, map, color, data, main;
  mesh.add(chunk(0x4110, points)).add(chunk(0x4140, uvs)).add(chunk(0x4120, faces));
  object.text("quad").add(chunk(0x4100, mesh));
  color.put(uint8_t{255}).put(uint8_t{255}).put(uint8_t{255});
  map.add(chunk(0xA300, Chunk().text("TEX.PNG")));
  material.add(chunk(0xA000, Chunk().text("mat")))
      .add(chunk(0xA020, chunk(0x0011, color)))
      .add(chunk(0xA200, map));
  data.add(chunk(0x3D3E, Chunk().put(uint32_t{3}))).add(chunk(0xAFFF, material)).add(chunk(0x4000, object));
  main.add(chunk(0x0002, Chunk().put(uint32_t{3}))).add(chunk(0x3D3D, data));
  return chunk(0x4D4D, main).bytes;
}

std::string write(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// The part's one mesh: two faces over [x0, x0 + 1] x [0, 1] at z = 0 (3DS: [0, 1] x 0 x [-1, 0],
// Assimp turning its z up to y up), the UV of every corner the corner's place on the quad.
void check_quad(const ModelPart& part, double x0, bool z_up, bool textured = true) {
  const TriangleMesh& m = part.mesh;
  REQUIRE(m.face_count() == 2);
  REQUIRE(m.has_uvs());
  for (size_t f = 0; f < 2; ++f)
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = m.corner(f, k);
      const double a = p.x() - x0, b = z_up ? -p.z() : p.y(), off = z_up ? p.y() : p.z();
      CHECK(std::abs(off) < 1e-6);
      CHECK((std::abs(a) < 1e-6 || std::abs(a - 1) < 1e-6));
      CHECK((std::abs(b) < 1e-6 || std::abs(b - 1) < 1e-6));
      CHECK(m.uvs[f][k].x() == doctest::Approx(a).epsilon(1e-6));
      CHECK(m.uvs[f][k].y() == doctest::Approx(b).epsilon(1e-6));
    }
  if (!textured) return;
  // tex.png, linear: red at the top left, the row below at sRGB 128.
  REQUIRE(part.base_color.width() == 4);
  REQUIRE(part.base_color.height() == 2);
  CHECK(part.base_color.at(0, 0)[0] == doctest::Approx(1).epsilon(1e-4));
  CHECK(part.base_color.at(2, 0)[2] == doctest::Approx(1).epsilon(1e-4));
  CHECK(part.base_color.at(1, 1)[1] == doctest::Approx(srgb_to_linear(128 / 255.0f)).epsilon(1e-3));
}

// The quad as Blender 2.48 writes it (blend_file.hpp): one MFace of four corners, its UVs a
// MTFace, its object moved 2 along x by its matrix (obmat, columns: the translation is its fourth
// row), and one material of diffuse colour (0.8, 0.4, 0.2). Only the structs and fields Assimp's
// importer reads are in its catalogue.
std::string blend_quad() {
  test::BlendFile b;
  b.define("ID", {{"char", "name[66]"}, {"short", "flag"}});
  b.define("ListBase", {{"void", "*first"}, {"void", "*last"}});
  b.define("MVert", {{"float", "co[3]"}, {"short", "no[3]"}, {"char", "flag"}, {"char", "bweight"}});
  b.define("MFace", {{"int", "v1"},
                     {"int", "v2"},
                     {"int", "v3"},
                     {"int", "v4"},
                     {"short", "mat_nr"},
                     {"char", "edcode"},
                     {"char", "flag"}});
  b.define("MTFace", {{"float", "uv[4][2]"}});
  b.define("Material", {{"ID", "id"}, {"float", "r"}, {"float", "g"}, {"float", "b"}});
  b.define("Mesh", {{"ID", "id"},
                    {"int", "totface"},
                    {"int", "totedge"},
                    {"int", "totvert"},
                    {"int", "pad"},
                    {"MFace", "*mface"},
                    {"MTFace", "*mtface"},
                    {"MVert", "*mvert"},
                    {"Material", "**mat"}});
  b.define("Object", {{"ID", "id"},
                      {"short", "type"},
                      {"short", "pad"},
                      {"float", "obmat[4][4]"},
                      {"Object", "*parent"},
                      {"void", "*data"}});
  b.define("Base", {{"Base", "*next"}, {"Base", "*prev"}, {"Object", "*object"}});
  b.define("Scene", {{"ID", "id"}, {"Base", "*basact"}, {"ListBase", "base"}});
  auto id = [](const std::string& name) { return test::BlendRecord().chars(name, 66).put(int16_t{0}); };
  test::BlendRecord verts, face, uvs;
  const float corners[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (const auto& c : corners) {
    verts.put(c[0]).put(c[1]).put(0.f).put(int16_t{0}).put(int16_t{0}).put(int16_t{32767});
    verts.put(char{0}).put(char{0});
    uvs.put(c[0]).put(c[1]);  // each corner's UV its place in the quad
  }
  face.put(0).put(1).put(2).put(3).put(int16_t{0}).put(char{0}).put(char{0});  // v4 0 would be a triangle
  const uint64_t mvert = b.block("DATA", "MVert", verts.bytes, 4),
                 mface = b.block("DATA", "MFace", face.bytes, 1),
                 mtface = b.block("DATA", "MTFace", uvs.bytes, 1);
  const uint64_t material = b.block("MA", "Material", id("MAclay").put(0.8f).put(0.4f).put(0.2f).bytes, 1);
  const uint64_t materials = b.block("DATA", "Material", test::BlendRecord().pointer(material).bytes, 1);
  const uint64_t mesh = b.block("ME", "Mesh",
                                id("MEQuad")
                                    .put(1)
                                    .put(0)
                                    .put(4)
                                    .put(0)
                                    .pointer(mface)
                                    .pointer(mtface)
                                    .pointer(mvert)
                                    .pointer(materials)
                                    .bytes,
                                1);
  test::BlendRecord object = id("OBQuad").put(int16_t{1}).put(int16_t{0});  // type 1: a mesh
  for (int column = 0; column < 4; ++column)
    for (int row = 0; row < 4; ++row) object.put(column == 3 && row == 0 ? 2.f : column == row ? 1.f : 0.f);
  const uint64_t ob = b.block("OB", "Object", object.pointer(0).pointer(mesh).bytes, 1);
  const uint64_t base =
      b.block("DATA", "Base", test::BlendRecord().pointer(0).pointer(0).pointer(ob).bytes, 1);
  b.block("SC", "Scene", id("SCScene").pointer(base).pointer(base).pointer(base).bytes, 1);
  return b.bytes();
}

}  // namespace

TEST_CASE(
    "a Blender file of our own making through Assimp: the quad as one face of four, its object's move, UVs, "
    "colour") {
  const std::string d = test::temp_folder("assimp-blend");
  const std::string f = write(d + "/quad.blend", blend_quad());
  const std::vector<ModelPart> parts = load_model_parts(f);
  REQUIRE(parts.size() == 1);
  check_quad(parts[0], 2, false, false);
  // Its material's diffuse colour, as a constant texture.
  REQUIRE(parts[0].base_color.width() == 64);
  const Rgba c = parts[0].base_color.at(10, 20);
  CHECK(c[0] == doctest::Approx(0.8).epsilon(1e-6));
  CHECK(c[1] == doctest::Approx(0.4).epsilon(1e-6));
  CHECK(c[2] == doctest::Approx(0.2).epsilon(1e-6));
  // And it renders, framed, in both mappings.
  for (const char* mapping : {"backward", "forward"}) {
    const test::RunResult r =
        test::run_tool(fmt::format("render {} -o {}/{}.png --mapping {} --quiet", f, d, mapping, mapping));
    CHECK(r.exit_code == 0);
  }
}

TEST_CASE("COLLADA, FBX, 3DS and DirectX files through Assimp: the quad, its node's move, UVs, texture") {
  const std::string d = test::temp_folder("assimp-formats");
  write_texture(d + "/tex.png");
  const std::string dae = write(d + "/quad.dae", kCollada), x = write(d + "/quad.x", kDirectX),
                    fbx = write(d + "/quad.fbx", kFbx), tds = write(d + "/quad.3ds", three_ds());
  for (const std::string& f : {dae, x, fbx, tds}) {
    CAPTURE(f);
    REQUIRE(is_part_model(f));
    const std::vector<ModelPart> parts = load_model_parts(f);
    REQUIRE(parts.size() == 1);
    check_quad(parts[0], f == tds ? 0 : 2, f == tds);
  }
  // COLLADA's camera: its node's place, looking down its -z, 60 degrees across at 3:2.
  REQUIRE(model_camera_count(dae) == 1);
  const ModelCamera c = load_model_camera(dae, 0);
  CHECK((c.eye - Vec3(2.5, 0.5, 3)).norm() < 1e-6);
  CHECK(((c.target - c.eye).normalized() - Vec3(0, 0, -1)).norm() < 1e-6);
  CHECK(c.aspect == doctest::Approx(1.5));
  CHECK(c.fov_y_deg == doctest::Approx(2 * std::atan(std::tan(M_PI / 6) / 1.5) * 180 / M_PI).epsilon(1e-5));
  CHECK(model_camera_count(x) == 0);
  CHECK_THROWS_WITH_AS(load_model_camera(x, 0),
                       doctest::Contains("no camera 0: it has 0 perspective cameras"), InputError);
}

// AC3D, a format only Assimp reads: one surface of the given corners, textured by tex.png (Assimp
// reads an AC3D object's UVs only with a texture), with UVs x / 2, y / 2.
std::string ac3d(const std::vector<Vec2>& corners) {
  std::string s =
      "AC3Db\nMATERIAL \"m\" rgb 1 1 1  amb 0.2 0.2 0.2  emis 0 0 0  spec 0 0 0  shi 10  trans 0\n"
      "OBJECT world\nkids 1\nOBJECT poly\nname \"L\"\ntexture \"tex.png\"\nnumvert " +
      std::to_string(corners.size()) + "\n";
  for (const Vec2& c : corners) s += fmt::format("{} {} 0\n", c.x(), c.y());
  s += fmt::format("numsurf 1\nSURF 0x10\nmat 0\nrefs {}\n", corners.size());
  for (size_t i = 0; i < corners.size(); ++i)
    s += fmt::format("{} {} {}\n", i, corners[i].x() / 2, corners[i].y() / 2);
  return s + "kids 0\n";
}

TEST_CASE(
    "a concave polygon through Assimp is cut as splat's OBJ reader cuts it, and one that crosses itself is "
    "fanned") {
  const std::string d = test::temp_folder("assimp-polygon");
  write_texture(d + "/tex.png");
  // An L of area 3. Assimp 5.2's own triangulation cuts it into triangles that reach out of it
  // and overlap, of area 4.
  const std::string l = write(d + "/l.ac", ac3d({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}));
  const std::vector<ModelPart> parts = load_model_parts(l);
  REQUIRE(parts.size() == 1);
  const TriangleMesh& m = parts[0].mesh;
  CHECK(m.face_count() == 4);
  const test::Moments mm = test::moments({&m});
  CHECK(mm.area == doctest::Approx(3).epsilon(1e-12));
  // The L's centroid: its 2 x 1 foot at (1, 0.5), its 1 x 1 leg at (0.5, 1.5).
  CHECK((mm.centroid - Vec3(5.0 / 6, 5.0 / 6, 0)).norm() < 1e-6);
  // Each corner's own UV (AC3D's v runs up, as splat's): the centroid's, halved.
  CHECK((mm.uv - Vec2(5.0 / 12, 5.0 / 12)).norm() < 1e-6);
  // A bow-tie crosses itself: fanned from its first corner, as Assimp's own step and viewers
  // draw it (Khronos's duck.dae has such a folded quad), and said once.
  const std::string bow = write(d + "/bow.ac", ac3d({{0, 0}, {2, 2}, {2, 0}, {0, 2}}));
  const std::vector<ModelPart> bow_parts = load_model_parts(bow);
  REQUIRE(bow_parts.size() == 1);
  const TriangleMesh& b = bow_parts[0].mesh;
  REQUIRE(b.face_count() == 2);
  CHECK(b.corner(0, 0) == Vec3(0, 0, 0));
  CHECK(b.corner(1, 0) == Vec3(0, 0, 0));
  CHECK(b.corner(1, 2) == Vec3(0, 2, 0));
  const test::RunResult r = test::run_tool("render " + bow + " -o " + d + "/bow.png --quiet");
  CHECK(r.exit_code == 0);
  CHECK(
      r.err.find("bow.ac: node 'L', mesh 0: 1 polygons cross themselves: fanned from their first corners") !=
      std::string::npos);
}

TEST_CASE("a Blender file through Assimp: a plane and its packed texture") {
  const std::string f =
      std::string(SPLAT_SOURCE_DIR) + "/tests/mesh/data/TexturedPlane_ImageUvPacked_248.blend";
  const std::vector<ModelPart> parts = load_model_parts(f);
  REQUIRE(parts.size() == 1);
  const TriangleMesh& m = parts[0].mesh;
  CHECK(m.face_count() == 2);
  REQUIRE(m.has_uvs());
  // The plane's UVs span the unit square; its image is packed in the file, not beside it.
  Vec2 lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const auto& f3 : m.uvs)
    for (const Vec2& uv : f3) lo = lo.cwiseMin(uv), hi = hi.cwiseMax(uv);
  CHECK((lo - Vec2(0, 0)).norm() < 1e-5);
  CHECK((hi - Vec2(1, 1)).norm() < 1e-5);
  CHECK(parts[0].base_color.width() > 64);
  CHECK(model_camera_count(f) == 1);
}

TEST_CASE("an Assimp model renders in both mappings, its texture where the quad is") {
  const std::string d = test::temp_folder("assimp-render");
  write_texture(d + "/tex.png");
  write(d + "/quad.dae", kCollada);
  for (const Mapping mapping : {Mapping::backward, Mapping::forward}) {
    CAPTURE(static_cast<int>(mapping));
    // Straight at the quad from its middle, unlit: the texture's columns side by side.
    const std::string scene = R"({
      "camera": {"eye": [2.5, 0.5, 2], "target": [2.5, 0.5, 0], "fov_y_deg": 30, "width": 96, "height": 96},
      "shading": {"model": "none"}, "render": {"filter": "box"},
      "objects": [{"mesh": {"file": "quad.dae"}}]})";
    SceneRenderOptions o;
    o.quiet = true;
    const Image im = render_scene(parse_scene_text(scene, d + "/s.json"), mapping, o).color;
    // The quad spans 1 / (2 tan 15 deg) / 2 of the width: 48 +- 44.8 px. Texel column 0 is red,
    // column 2 blue; the top row is the bright one (v up, t down).
    const Rgba left = im.at(20, 30), third = im.at(60, 30), low = im.at(20, 70);
    CHECK(left[0] == doctest::Approx(1).epsilon(0.02));
    CHECK(left[1] < 0.02);
    CHECK(third[2] == doctest::Approx(1).epsilon(0.02));
    CHECK(low[0] == doctest::Approx(srgb_to_linear(128 / 255.0f)).epsilon(0.03));
  }
}

TEST_CASE("files Assimp cannot read are refused in one line with its reason, a crash inside it too") {
  const std::string d = test::temp_folder("assimp-refusals");
  const std::string bad_x = write(d + "/bad.x", "xof 0303txt 0032\nFrame { Mesh { 4; 0.0;0.0;");
  CHECK_THROWS_WITH_AS(load_model_parts(bad_x), doctest::Contains("bad.x: "), InputError);
  const std::string bad_dae = write(d + "/bad.dae", "<?xml version=\"1.0\"?><COLLADA><library_geometries>");
  CHECK_THROWS_AS(load_model_parts(bad_dae), InputError);
  const std::string bad_3ds = write(d + "/bad.3ds", "MM\x01\x02 not a 3DS file");
  CHECK_THROWS_WITH_AS(load_model_parts(bad_3ds), doctest::Contains("bad.3ds: Chunk is too large"),
                       InputError);
  const std::string bad_fbx = write(d + "/bad.fbx", "; FBX 7.4.0 project file\nObjects: { Geometry: 1, \"");
  CHECK_THROWS_AS(load_model_parts(bad_fbx), InputError);
  // An MD2 header of one triangle and no vertices: Assimp 5.2 reads past its arrays and dies.
  // The import runs in a child process, so the file is refused, the process lives on.
  std::string md2(256, '\0');
  // ident, version, skin width and height, frame size, skins, vertices, texture coordinates,
  // triangles, GL commands, frames, then the offsets of skins, coordinates, triangles, frames, GL
  // commands and the end.
  const int32_t header[] = {0x32504449, 8, 1, 1, 40, 0, 0, 0, 1, 0, 1, 0, 0, 0x44, 0x50, 0, 0x100};
  std::memcpy(md2.data(), header, sizeof header);
  const std::string crash = write(d + "/crash.md2", md2);
  CHECK_THROWS_WITH_AS(load_model_parts(crash), doctest::Contains("crash.md2: Assimp crashed reading it"),
                       InputError);
  // The whole command: one line, exit 1, no image.
  const test::RunResult r = test::run_tool("render " + crash + " -o " + d + "/c.png");
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("Assimp crashed reading it") != std::string::npos);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK(!fs::exists(d + "/c.png"));
  // An IQM file on which Assimp 5.2 allocates without end: the child's address space is bounded
  // by the memory budget, so its allocation fails (it took the machine's 24 GB and the kernel's
  // OOM killer).
  const std::string iqm = std::string(SPLAT_SOURCE_DIR) + "/tests/mesh/data/InvalidMeshOffset.iqm";
  CHECK_THROWS_WITH_AS(
      load_model_parts(iqm),
      doctest::Contains("InvalidMeshOffset.iqm: Assimp asked for more than the 12 GiB memory budget"),
      InputError);
}

TEST_CASE("a texture that is not there: the material colour, said once") {
  const std::string d = test::temp_folder("assimp-missing-texture");
  write(d + "/quad.dae", kCollada);  // no tex.png beside it
  const std::vector<ModelPart> parts = load_model_parts(d + "/quad.dae");
  REQUIRE(parts.size() == 1);
  CHECK(parts[0].base_color.width() == 64);
  const test::RunResult r = test::run_tool("render " + d + "/quad.dae -o " + d + "/q.png --quiet");
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("material 0 'mat': its texture 'tex.png' is not there: its colour instead") !=
        std::string::npos);
  CHECK(fs::exists(d + "/q.png"));
}

TEST_CASE(
    "the kept readers and Assimp agree on the files they both read: OBJ (a keyhole too), PLY, STL, OFF") {
  const std::string d = test::temp_folder("assimp-agree");
  // An L-shaped hexagon with its UVs and a triangle, in the plane z = 0.5. Assimp 5.2's
  // aiProcess_Triangulate cuts the L into triangles that reach out of it (4 for 3); both readers cut
  // it as splat does.
  write(d + "/l.obj",
        "v 0 0 0.5\nv 2 0 0.5\nv 2 1 0.5\nv 1 1 0.5\nv 1 2 0.5\nv 0 2 0.5\nv 3 0 0.5\nv 4 0 0.5\nv 3 1 0.5\n"
        "vt 0 0\nvt 1 0\nvt 1 0.5\nvt 0.5 0.5\nvt 0.5 1\nvt 0 1\nvt 0.2 0.2\nvt 0.4 0.2\nvt 0.2 0.4\n"
        "f 1/1 2/2 3/3 4/4 5/5 6/6\nf 7/7 8/8 9/9\n");
  write(d + "/q.ply",
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "property float u\nproperty float v\nelement face 1\nproperty list uchar int "
        "vertex_indices\nend_header\n"
        "0 0 0 0 0\n2 0 0 1 0\n2 1 1 1 1\n0 1 1 0 1\n4 0 1 2 3\n");
  write(
      d + "/t.stl",
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 3 0 0\nvertex 0 2 0\nendloop\nendfacet\n"
      "facet normal 0 0 1\nouter loop\nvertex 3 0 0\nvertex 3 2 1\nvertex 0 2 0\nendloop\nendfacet\nendsolid "
      "t\n");
  write(d + "/p.off", "OFF\n5 1 0\n0 0 0\n2 0 0\n3 1 0\n1 2 0\n-1 1 0\n5 0 1 2 3 4\n");
  // A keyhole: a 4 x 4 square bridged to its 2 x 2 hole, one f line that names two vertices
  // twice. OpenMesh's reader drops the repeated corners (a wedge of 2 cut out); read as written,
  // it is 8 triangles of area 12, as Assimp's are.
  write(d + "/k.obj",
        "v 0 0 0\nv 4 0 0\nv 4 4 0\nv 0 4 0\nv 1 1 0\nv 1 3 0\nv 3 3 0\nv 3 1 0\n"
        "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.25 0.25\nvt 0.25 0.75\nvt 0.75 0.75\nvt 0.75 0.25\n"
        "f 1/1 2/2 3/3 4/4 1/1 5/5 6/6 7/7 8/8 5/5\n");
  for (const char* name : {"l.obj", "q.ply", "t.stl", "p.off", "k.obj"}) {
    CAPTURE(std::string(name));
    const std::string f = d + "/" + name;
    const TriangleMesh own = load_mesh(f);
    test::check_assimp_agrees({&own}, f);
  }
  const TriangleMesh l = load_mesh(d + "/l.obj");
  CHECK(test::moments({&l}).area == doctest::Approx(3 + 0.5));  // the L's 3 and the triangle's 1/2
  const TriangleMesh k = load_mesh(d + "/k.obj");
  const test::Moments km = test::moments({&k});
  CHECK(k.face_count() == 8);
  CHECK(km.area == doctest::Approx(12).epsilon(1e-12));
  CHECK((km.centroid - Vec3(2, 2, 0)).norm() < 1e-12);
  CHECK((km.uv - Vec2(0.5, 0.5)).norm() < 1e-12);  // each corner's own UV, the hole's too
}
