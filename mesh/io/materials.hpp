#pragma once
/// OBJ materials: the faces' `usemtl` names (read with the mesh, load.hpp) and the MTL library's
/// diffuse colour `Kd` and texture `map_Kd`, the only parts a texture-filtering renderer uses.

#include <string>
#include <vector>

#include "core/geometry/linalg.hpp"

namespace splat {

struct Material {
  std::string name;
  Vec3 kd{1, 1, 1};       ///< diffuse colour, linear; the colour where there is no map
  std::string map_kd;     ///< the texture file, resolved against the MTL's folder; "" if none
  std::string where;      ///< "x.mtl:LINE" of its newmtl line
  std::string map_where;  ///< "x.mtl:LINE" of its map_Kd line
};

/// A file named inside a model or material file `file` (a texture), found as viewers find it: as
/// written, against `file`'s folder, Windows separators read as `/`; Blender's `//` as that
/// folder; a drive letter or a path from the root also tried against that folder; a name that
/// differs only in case (3DS and X files written on Windows name "WOOD.JPG" for wood.jpg); and at
/// last the file of that name beside `file` (exporters often write the artist's own folders).
/// "" if there is none.
std::string find_named_file(const std::string& written, const std::string& file);

/// The materials of an MTL file, in order. Names and file names may hold spaces, map_Kd's options
/// (`-s 1 1 1`, ...) are skipped; a map_Kd file is found by find_named_file, and one not found is
/// an InputError naming the MTL line.
std::vector<Material> read_mtl(const std::string& path);

/// In an OBJ file: the mtllib file (resolved, "" if none) with its line, and per `f` line, in
/// order, the index of its `usemtl` name in `names` (-1 before any usemtl).
struct ObjMaterialUse {
  std::string library, library_where;
  std::vector<std::string> names;
  std::vector<int> face_material;
};
ObjMaterialUse read_obj_material_use(const std::string& path);

}  // namespace splat
