#pragma once
/// A triangle mesh as the renderers use it: vertex positions, and per corner (halfedge) a UV and
/// a normal, so that a UV seam or a crease is just two corners that differ. UVs are in [0,1]
/// units (v up, as in OBJ); a texture of W x H texels maps them to texel units as
/// s = u W, t = (1 - v) H (docs/design.md section 2).

#include <array>
#include <string>
#include <vector>

#include "core/geometry/linalg.hpp"

namespace splat {

struct TriangleMesh {
  std::vector<Vec3> positions;
  std::vector<std::array<int, 3>> faces;
  std::vector<std::array<Vec2, 3>> uvs;      ///< per corner; empty if the mesh has none
  std::vector<std::array<Vec3, 3>> normals;  ///< per corner; filled by compute_normals if absent
  /// Per corner, linear RGB: the file's vertex colours (OBJ `v x y z r g b`, PLY red green blue,
  /// glTF COLOR_0); empty if it has none. A surface point's colour is the texture's times them.
  std::vector<std::array<Vec3, 3>> colors;
  /// Per face, an index into `materials` (OBJ usemtl); empty if the file names no materials.
  std::vector<int> material;
  std::vector<std::string> materials;  ///< the names, in order of first use
  std::string material_library;        ///< the OBJ's mtllib, resolved against its folder
  std::string material_where;          ///< "x.obj:LINE" of the mtllib line (x.ply:LINE of TextureFile)
  std::string texture_file;            ///< a PLY's `comment TextureFile` (MeshLab's), resolved

  size_t face_count() const { return faces.size(); }
  bool has_uvs() const { return !uvs.empty(); }
  bool has_colors() const { return !colors.empty(); }
  Vec3 corner(size_t f, int k) const { return positions[faces[f][k]]; }
  std::string to_string() const;
};

/// What validation removed, by cause (each such face is dropped and counted, never fatal).
struct MeshReport {
  size_t faces_read = 0;
  size_t degenerate = 0;  ///< zero area, or an index repeated
  size_t non_finite = 0;  ///< a NaN or infinite position, UV or normal
  size_t duplicate = 0;   ///< the same three vertices as an earlier face
  size_t kept() const { return faces_read - degenerate - non_finite - duplicate; }
};

/// Drops degenerate, non-finite and duplicate faces; returns the counts.
MeshReport validate(TriangleMesh& mesh);

/// Each vertex's position as an id: vertices at one position (to 1e-9 of the mesh's size), the
/// copies a UV seam or a normal crease splits, share one.
std::vector<int> welded_vertices(const TriangleMesh& mesh);

/// True if a closed mesh's faces are wound inwards (clockwise seen from outside): its signed
/// volume, sum p0 . (p1 x p2) / 6 over the faces, is negative. Such files are common (a mirrored
/// export); the forward's culling of faces turned away then keeps the inside instead.
bool inward_wound(const TriangleMesh& mesh);

/// True if some face's UV triangle has an area: an exporter's placeholder UVs (every corner at
/// one point, as a model written with a single `vt` has) map the texture to nothing forward,
/// where no texel lies inside any face, and to one texel's colour backward.
bool has_uv_area(const TriangleMesh& mesh);

/// Area-weighted vertex normals written to every corner (for meshes without normals).
void compute_normals(TriangleMesh& mesh);

/// p' = R p s + t, with R = Rz Ry Rx (rotate about x, then y, then z; degrees); normals by R.
/// The scene's rotation of an object: about z, then y, then x (rotate_deg's order of application is x, y, z).
Mat3 rotation_from_degrees(const Vec3& rotate_deg);
void transform(TriangleMesh& mesh, double scale, const Vec3& rotate_deg, const Vec3& translate);

/// Per-face tangent frame T = dp/du (3x2, world units per texel) for a texture of the given
/// size; zero where the face's UVs are degenerate.
Eigen::Matrix<double, 3, 2> tangent_frame(const TriangleMesh& mesh, size_t face, int tex_width,
                                          int tex_height);

/// UV (v up) to texel units (t down).
inline Vec2 uv_to_texel(const Vec2& uv, int width, int height) {
  return {uv.x() * width, (1.0 - uv.y()) * height};
}

}  // namespace splat
