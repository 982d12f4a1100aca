#pragma once
/// The four formats splat reads and writes through their own libraries (libpng, libjpeg-turbo,
/// libtiff, OpenEXR), so that a run needs no OpenImageIO. Every other format, and files of these
/// four in layouts the readers here do not take, go through OpenImageIO's module (oiio_module.hpp).

#include <optional>
#include <string>

#include "core/geometry/pixel_window.hpp"
#include "core/image/io/file_options.hpp"
#include "core/image/io/file_pixels.hpp"

namespace splat {

enum class FileFormat { png, jpeg, tiff, exr, other };

/// The format a name's extension chooses for writing.
FileFormat format_of_name(const std::string& path);
/// The format of a file's first bytes (its signature), `other` when it is none of the four.
FileFormat format_of_content(const std::string& path);

/// Each reader returns nothing when the file is of its format but in a layout it leaves to
/// OpenImageIO (a palette TIFF, a CMYK JPEG, an EXR without R, G, B or Y channels); a damaged
/// file is an InputError naming it.
std::optional<FilePixels> read_png(const std::string& path);
std::optional<FilePixels> read_jpeg(const std::string& path);
std::optional<FilePixels> read_tiff(const std::string& path);
std::optional<FilePixels> read_exr(const std::string& path);
/// Every channel of an EXR, as read_exr_channels (image_io.hpp) gives them.
ExrChannels read_exr_planes(const std::string& path);
/// The same over the pixels of `window` (in the data window's coordinates) alone: of a tiled
/// file only the tiles that meet it are read, so a window of a gigapixel file costs its pixels.
ExrChannels read_exr_window(const std::string& path, const PixelWindow& window);

/// Writers write `file` to `tmp` (the caller renames it into place); an InputError names `path`.
void write_png(const std::string& path, const std::string& tmp, const FileToWrite& file);
void write_jpeg(const std::string& path, const std::string& tmp, const FileToWrite& file);
void write_tiff(const std::string& path, const std::string& tmp, const FileToWrite& file);
void write_exr(const std::string& path, const std::string& tmp, const FileToWrite& file);

/// String metadata `name` of a PNG (its text chunks) or EXR (its header): nothing where the
/// format keeps none of splat's metadata.
std::optional<std::string> read_png_text(const std::string& path, const std::string& name);
std::optional<std::string> read_exr_attribute(const std::string& path, const std::string& name);

/// An InputError unless a width x height image fits the pixel budget (2^28 pixels).
void check_pixel_budget(const std::string& path, long long width, long long height);

/// An InputError when a compressed file's header claims more samples than its compression could
/// fit in a file its size: more than `ratio` bytes of samples a byte of file, plus 1 MB (deflate,
/// PNG's and TIFF's zip, stops at 1032 to 1; LZW at 2730; JPEG at 64 bits a block at most about
/// 200; OpenEXR's by its compression, in exr_file.cpp). A damaged or hostile 100-byte file must not make
/// splat allocate gigabytes before it finds the data missing.
void check_claimed_size(const std::string& path, long long width, long long height, double bytes_per_pixel,
                        double ratio);

}  // namespace splat
