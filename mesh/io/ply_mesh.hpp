#pragma once
/// PLY meshes: the header and an ASCII body checked before OpenMesh reads the file, the copy
/// OpenMesh is given where the file's header would derail it, and MeshLab's texture comment
/// (load.cpp): internal to the mesh reader.

#include <string>

#include "mesh/io/ply_file.hpp"

namespace splat {

// The header by ply_file's parser under its `words` rule (PlyHeaderRule), then an ASCII body
// as OpenMesh will read it (check_ply_ascii_body).
PlyFile check_ply_header(const std::string& path);

// OpenMesh's PLY reader takes a vertex's UV from properties named u, v (or s, t); MeshLab writes
// texture_u, texture_v, which it ignores: the mesh would have no UVs. And it reads a header word by
// word, so a line of no keyword (check_ply_header lets one pass) derails it. Such a file is read
// from a copy whose header (`file`'s lines) names the UVs u, v and makes those lines comments,
// its lines ended by "\n" alone, its format line second (OpenMesh reads the two words after "ply" as the
// format: a comment first made it refuse the file, or loop without end where the comment's third word is not
// a number, found by fuzzing), the body byte for byte the same. Returns the path to read and, for a copy,
// sets `copy` to remove it after.
std::string ply_for_openmesh(const std::string& path, const PlyFile& file, std::string& copy);

// MeshLab names a PLY's texture in its header: "comment TextureFile name.png", against the
// PLY's folder.
void ply_texture_file(const std::string& path, const PlyFile& ply, std::string& file, std::string& where);

}  // namespace splat
