#pragma once
/// The header splat writes an OpenEXR file with (exr_file.cpp), shared by the scanline writer and
/// the tiled one (tiled_exr.cpp): internal to core/image/io.

#include <OpenEXR/ImfHeader.h>

#include "core/image/io/file_pixels.hpp"

namespace splat {

/// ZIP compression, a FLOAT channel per name of file.channel_names(), the file's attributes as
/// strings (DateTime as capDate, a fixed capDate where none is given) and its matrices as m44f;
/// OpenEXR's thread pool set to every core.
Imf::Header exr_header(const FileToWrite& file);

}  // namespace splat
