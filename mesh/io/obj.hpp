#pragma once
/// OBJ files' faces as their `f` lines write them, checked before OpenMesh reads the file
/// (load.cpp): internal to the mesh reader.

#include <string>
#include <vector>

#include "core/geometry/linalg.hpp"

namespace splat {

// An OBJ's faces as its f lines write them: each corner's vertex and texture coordinate. The
// faces are built from these, not from OpenMesh's half-edge faces, which cannot hold what OBJ
// files carry: a face that visits a vertex twice (a keyhole, an outline bridged to its hole by a
// doubled edge) loses its repeated corners and a wedge; a face wound against its neighbour
// across an edge (a complex edge) is added on copies of its vertices, and its UVs land on other
// corners. OpenMesh still reads the vertices (in the file's order), their normals and colours.
struct ObjFaces {
  std::vector<int> v, vt;               ///< every corner's, 0-based; vt -1 where the corner has none
  std::vector<size_t> start;            ///< face k's corners are [start[k], start[k + 1])
  std::vector<long long> f_line;        ///< face k's place among all the f lines (usemtl's order)
  std::vector<long long> line;          ///< face k's line in the file
  std::vector<Vec2> texcoords;          ///< the vt lines
  long long vertices = 0, f_lines = 0;  ///< v lines, f lines
};

// OpenMesh 9's OBJ reader indexes its vertex and texture coordinate lists with a face's numbers
// unchecked (found by fuzzing: a face before any vertex is a crash). So every face's indices are
// checked first against the vertices, UVs and normals defined before it (the OBJ rule; negative
// indices count back from the last). Returns the faces as written (ObjFaces).
ObjFaces check_obj_indices(const std::string& path);

}  // namespace splat
