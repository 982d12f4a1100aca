#pragma once
/// Mesh files (OBJ, PLY, OFF, STL) through OpenMesh, with per-corner UVs when the file has them
/// and normals computed when it has none.

#include <string>

#include "mesh/data/triangle_mesh.hpp"

namespace splat {

/// Loads, triangulates polygons (triangulate.hpp), validates and fills normals. An InputError
/// names the file when it is missing, unreadable or has no faces.
TriangleMesh load_mesh(const std::string& path, MeshReport* report = nullptr);

}  // namespace splat
