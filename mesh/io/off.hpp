#pragma once
/// OFF files' headers and ASCII bodies, checked before OpenMesh reads the file (load.cpp):
/// internal to the mesh reader.

#include <string>

namespace splat {

// OpenMesh 9's OFF reader reserves whatever its header counts say (found by fuzzing: a header of
// "OFF 0 ]]]" asked for 4.6 GB). So an ASCII OFF header must hold three whole counts, and the
// vertices and faces they promise must fit in the file (each takes at least 2 bytes).
void check_off_header(const std::string& path);

}  // namespace splat
