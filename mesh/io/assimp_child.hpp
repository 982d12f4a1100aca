#pragma once
/// Assimp's import run in a child process. Assimp's parsers have known faults on malformed files
/// (the corpus of its own tests crashes 5.2 on a dozen: out-of-bounds indices, a double free, a
/// loop without end) and print to the terminal on their own; a renderer that must answer every
/// file with an image or one line cannot let them take the process down. The child imports,
/// sends the scene back through a pipe, and exits; a crash, a time-out or a read past the memory
/// budget is a refusal naming it.

#include <string>

#include "mesh/io/assimp_module.hpp"

namespace splat::assimp {

/// The module's read() in a child: false with the reason (Assimp's, or "Assimp crashed reading it
/// (signal 11)", or the time-out's) where there is no scene.
bool read_in_child(Module& module, const std::string& path, long max_faces, double timeout_seconds,
                   ImportedScene& out, std::string& error);

}  // namespace splat::assimp
