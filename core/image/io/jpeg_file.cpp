// JPEG through libjpeg-turbo. Its errors longjmp back to the step that failed, which holds no
// C++ object with a destructor.
#include <csetjmp>
#include <cstdio>
#include <cstring>

#include <jpeglib.h>

#include "core/base/error.hpp"
#include "core/image/io/file_options.hpp"
#include "core/image/io/formats.hpp"

namespace splat {

namespace {

struct JpegErrors {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = "";
};

[[noreturn]] void on_error(j_common_ptr info) {
  auto* errors = reinterpret_cast<JpegErrors*>(info->err);
  info->err->format_message(info, errors->message);
  std::longjmp(errors->jump, 1);
}
void on_message(j_common_ptr, int) {}

struct File {
  std::FILE* f;
  ~File() {
    if (f) std::fclose(f);
  }
};

// A libjpeg (de)compressor whose errors longjmp to errors.jump, destroyed with it.
template <class Info, void (*destroy)(Info*)>
struct Codec {
  Info info{};
  JpegErrors errors;
  Codec() {
    info.err = jpeg_std_error(&errors.mgr);
    errors.mgr.error_exit = on_error;
    errors.mgr.emit_message = on_message;
  }
  ~Codec() { destroy(&info); }
  Codec(const Codec&) = delete;
  Codec& operator=(const Codec&) = delete;
};

using Decoder = Codec<jpeg_decompress_struct, jpeg_destroy_decompress>;
using Encoder = Codec<jpeg_compress_struct, jpeg_destroy_compress>;

bool read_header(Decoder& d, std::FILE* f) {
  if (setjmp(d.errors.jump)) return false;
  jpeg_create_decompress(&d.info);
  jpeg_stdio_src(&d.info, f);
  jpeg_read_header(&d.info, TRUE);
  return true;
}

bool read_rows(Decoder& d, unsigned char* out, size_t row_bytes) {
  if (setjmp(d.errors.jump)) return false;
  jpeg_start_decompress(&d.info);
  while (d.info.output_scanline < d.info.output_height) {
    JSAMPROW row = out + d.info.output_scanline * row_bytes;
    jpeg_read_scanlines(&d.info, &row, 1);
  }
  jpeg_finish_decompress(&d.info);
  return true;
}

}  // namespace

std::optional<FilePixels> read_jpeg(const std::string& path) {
  File file{std::fopen(path.c_str(), "rb")};
  if (!file.f) input_error(path, "cannot read image: {}", std::strerror(errno));
  Decoder d;
  if (!read_header(d, file.f)) input_error(path, "cannot read image: JPEG: {}", d.errors.message);
  const J_COLOR_SPACE space = d.info.jpeg_color_space;
  if (space == JCS_CMYK || space == JCS_YCCK) return std::nullopt;  // OpenImageIO converts these
  d.info.out_color_space = space == JCS_GRAYSCALE ? JCS_GRAYSCALE : JCS_RGB;
  FilePixels out;
  out.width = static_cast<int>(d.info.image_width);
  out.height = static_cast<int>(d.info.image_height);
  check_pixel_budget(path, out.width, out.height);
  out.channels = space == JCS_GRAYSCALE ? 1 : 3;
  check_claimed_size(path, out.width, out.height, out.channels, 1100);
  out.codes.resize(static_cast<size_t>(out.width) * out.height * out.channels);
  if (!read_rows(d, out.codes.data(), static_cast<size_t>(out.width) * out.channels))
    input_error(path, "cannot read image: JPEG: {}", d.errors.message);
  return out;
}

namespace {

bool encode(Encoder& e, std::FILE* f, const FileToWrite& file, const char* software) {
  if (setjmp(e.errors.jump)) return false;
  jpeg_create_compress(&e.info);
  jpeg_stdio_dest(&e.info, f);
  e.info.image_width = static_cast<JDIMENSION>(file.width);
  e.info.image_height = static_cast<JDIMENSION>(file.height);
  e.info.input_components = file.color_channels;
  e.info.in_color_space = file.color_channels == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_set_defaults(&e.info);
  jpeg_set_quality(&e.info, 98, TRUE);  // OpenImageIO's default quality
  jpeg_start_compress(&e.info, TRUE);
  if (software[0])
    jpeg_write_marker(&e.info, JPEG_COM, reinterpret_cast<const JOCTET*>(software),
                      static_cast<unsigned>(std::strlen(software)));
  const auto* data = static_cast<const unsigned char*>(file.data);
  const size_t row_bytes = static_cast<size_t>(file.width) * file.color_channels;
  while (e.info.next_scanline < e.info.image_height) {
    JSAMPROW row = const_cast<unsigned char*>(data + e.info.next_scanline * row_bytes);
    jpeg_write_scanlines(&e.info, &row, 1);
  }
  jpeg_finish_compress(&e.info);
  return true;
}

}  // namespace

void write_jpeg(const std::string& path, const std::string& tmp, const FileToWrite& file) {
  if (file.color_channels != 1 && file.color_channels != 3)
    throw std::logic_error("JPEG holds gray or RGB: " + path);
  // The one attribute a JPEG comment carries: the software that made it.
  std::string software;
  for (const auto& [k, v] : file.attributes())
    if (k == "Software") software = v;
  File out{std::fopen(tmp.c_str(), "wb")};
  if (!out.f) input_error(path, "cannot write image: {}", std::strerror(errno));
  Encoder e;
  const bool ok = encode(e, out.f, file, software.c_str());
  const bool closed = std::fclose(out.f) == 0;
  out.f = nullptr;
  if (!ok) input_error(path, "cannot write image: JPEG: {}", e.errors.message);
  if (!closed) input_error(path, "cannot write image: {}", std::strerror(errno));
}

}  // namespace splat
