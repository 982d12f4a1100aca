// PNG through libpng. libpng reports errors by longjmp: each step that may fail runs in a
// function of its own that holds no C++ object with a destructor, and reports failure by value.
#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>

#include <png.h>

#include "core/base/error.hpp"
#include "core/image/io/file_options.hpp"
#include "core/image/io/formats.hpp"

namespace splat {

namespace {

struct PngErrors {
  char message[256] = "";
};

[[noreturn]] void on_error(png_structp png, png_const_charp message) {
  auto* errors = static_cast<PngErrors*>(png_get_error_ptr(png));
  // libpng's message for a file that ends early (fread came back short) says little.
  const bool short_read = std::strcmp(message, "Read Error") == 0;
  std::snprintf(errors->message, sizeof errors->message, "%s",
                short_read ? "the file ends early (truncated)" : message);
  png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}

struct File {
  std::FILE* f;
  ~File() {
    if (f) std::fclose(f);
  }
};

struct Reader {
  png_structp png = nullptr;
  png_infop info = nullptr;
  PngErrors errors;
  ~Reader() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};

// Header and transforms: palettes and low bit depths expanded, tRNS to alpha, 16-bit samples
// in the machine's order.
bool read_header(Reader& r, std::FILE* f) {
  if (setjmp(png_jmpbuf(r.png))) return false;
  png_init_io(r.png, f);
  png_read_info(r.png, r.info);
  const int type = png_get_color_type(r.png, r.info), depth = png_get_bit_depth(r.png, r.info);
  if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(r.png);
  if (type == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(r.png);
  if (png_get_valid(r.png, r.info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(r.png);
  if (depth == 16) png_set_swap(r.png);
  png_set_interlace_handling(r.png);
  png_read_update_info(r.png, r.info);
  return true;
}

bool read_rows(Reader& r, int passes, int height, size_t row_bytes, unsigned char* out) {
  if (setjmp(png_jmpbuf(r.png))) return false;
  for (int pass = 0; pass < passes; ++pass)
    for (int y = 0; y < height; ++y) png_read_row(r.png, out + y * row_bytes, nullptr);
  png_read_end(r.png, nullptr);
  return true;
}

std::string colorspace_of(Reader& r) {
  std::string declared;
  png_fixed_point gamma = 0;
  if (png_get_valid(r.png, r.info, PNG_INFO_sRGB))
    declared = "sRGB";
  else if (png_get_gAMA_fixed(r.png, r.info, &gamma) && gamma == PNG_FP_1)
    declared = "Linear";
  png_textp text = nullptr;
  const int n = png_get_text(r.png, r.info, &text, nullptr);
  for (int i = 0; i < n; ++i)
    if (std::strcmp(text[i].key, "oiio:ColorSpace") == 0) declared = text[i].text;
  return declared;
}

// Refuses a chunk whose length says more than the file holds: libpng allocates a chunk at its
// stated length before reading it, so a 426-byte file whose chunk said 1.7 GB took that memory and
// 4 s to fail (found by fuzzing). Walks the chunks (length, type, data, CRC) up to IEND.
void check_chunk_lengths(const std::string& path, std::FILE* f) {
  std::fseek(f, 0, SEEK_END);
  const long size = std::ftell(f);
  long at = 8;  // past the signature
  unsigned char head[8];
  while (at + 8 <= size) {
    std::fseek(f, at, SEEK_SET);
    if (std::fread(head, 1, 8, f) != 8) break;
    const unsigned long length =
        (static_cast<unsigned long>(head[0]) << 24) | (head[1] << 16) | (head[2] << 8) | head[3];
    const long left = size - at - 12;
    if (length > static_cast<unsigned long>(std::max(left, 0L)))
      input_error(path, "cannot read image: PNG chunk '{}' at byte {} claims {} bytes, the file has {} left",
                  std::string(reinterpret_cast<const char*>(head + 4), 4), at, length, std::max(left, 0L));
    if (std::memcmp(head + 4, "IEND", 4) == 0) break;
    at += 12 + static_cast<long>(length);
  }
  std::rewind(f);
}

void open_reader(const std::string& path, Reader& r, File& file) {
  file.f = std::fopen(path.c_str(), "rb");
  if (!file.f) input_error(path, "cannot read image: {}", std::strerror(errno));
  r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &r.errors, on_error, on_warning);
  if (!r.png) throw std::bad_alloc();
  r.info = png_create_info_struct(r.png);
  if (!r.info) throw std::bad_alloc();
  check_chunk_lengths(path, file.f);
  if (!read_header(r, file.f)) input_error(path, "cannot read image: PNG: {}", r.errors.message);
}

}  // namespace

std::optional<FilePixels> read_png(const std::string& path) {
  Reader r;
  File file{nullptr};
  open_reader(path, r, file);
  FilePixels out;
  out.width = static_cast<int>(png_get_image_width(r.png, r.info));
  out.height = static_cast<int>(png_get_image_height(r.png, r.info));
  check_pixel_budget(path, out.width, out.height);
  out.channels = png_get_channels(r.png, r.info);
  check_claimed_size(path, out.width, out.height, out.channels * png_get_bit_depth(r.png, r.info) / 8, 1100);
  out.associated = out.channels == 1 || out.channels == 3;  // PNG's alpha is never premultiplied
  out.colorspace = colorspace_of(r);
  const bool wide = png_get_bit_depth(r.png, r.info) == 16;
  const size_t row_bytes = png_get_rowbytes(r.png, r.info);
  const size_t samples = static_cast<size_t>(out.width) * out.height * out.channels;
  const int passes = png_set_interlace_handling(r.png);
  if (!wide) {
    out.codes.resize(samples);
    if (!read_rows(r, passes, out.height, row_bytes, out.codes.data()))
      input_error(path, "cannot read image: PNG: {}", r.errors.message);
    return out;
  }
  std::vector<uint16_t, HugePageAllocator<uint16_t>> raw(samples);
  if (!read_rows(r, passes, out.height, row_bytes, reinterpret_cast<unsigned char*>(raw.data())))
    input_error(path, "cannot read image: PNG: {}", r.errors.message);
  out.values.resize(samples);
  constexpr float scale = 1.0f / 65535.0f;
  for (size_t i = 0; i < samples; ++i) out.values[i] = raw[i] * scale;
  return out;
}

std::optional<std::string> read_png_text(const std::string& path, const std::string& name) {
  Reader r;
  File file{nullptr};
  open_reader(path, r, file);
  png_textp text = nullptr;
  const int n = png_get_text(r.png, r.info, &text, nullptr);
  for (int i = 0; i < n; ++i)
    if (name == text[i].key) return std::string(text[i].text, text[i].text_length);
  return std::string();
}

namespace {

struct Writer {
  png_structp png = nullptr;
  png_infop info = nullptr;
  PngErrors errors;
  ~Writer() { png_destroy_write_struct(&png, info ? &info : nullptr); }
};

bool write_all(Writer& w, std::FILE* f, const FileToWrite& file, png_text* texts, int n_texts, bool srgb) {
  if (setjmp(png_jmpbuf(w.png))) return false;
  png_init_io(w.png, f);
  static const int types[4] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                               PNG_COLOR_TYPE_RGB_ALPHA};
  png_set_IHDR(w.png, w.info, file.width, file.height, 8, types[file.color_channels - 1], PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // zlib level 1 with the Up row filter, not level 6 with adaptive filtering, which tries all
  // five filters on every row (docs/image-files.md has the measurement).
  png_set_compression_level(w.png, 1);
  png_set_filter(w.png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  if (srgb)
    png_set_sRGB_gAMA_and_cHRM(w.png, w.info, PNG_sRGB_INTENT_ABSOLUTE);
  else
    png_set_gAMA_fixed(w.png, w.info, PNG_FP_1);
  png_set_oFFs(w.png, w.info, 0, 0, PNG_OFFSET_PIXEL);
  png_set_text(w.png, w.info, texts, n_texts);
  png_write_info(w.png, w.info);
  const auto* row = static_cast<const unsigned char*>(file.data);
  const size_t row_bytes = static_cast<size_t>(file.width) * file.color_channels;
  for (int y = 0; y < file.height; ++y) png_write_row(w.png, row + y * row_bytes);
  png_write_end(w.png, w.info);
  return true;
}

}  // namespace

void write_png(const std::string& path, const std::string& tmp, const FileToWrite& file) {
  // The file's attributes as text chunks; the colour chunks follow "oiio:ColorSpace" (sRGB:
  // sRGB, gAMA and cHRM; else gAMA 1.0, linear).
  auto attributes = file.attributes();
  for (const auto& [name, m] : file.options->matrices)
    attributes.emplace_back(name, FileToWrite::matrix_text(m.data()));
  bool srgb = false;
  std::vector<png_text> texts;
  for (auto& [key, value] : attributes) {
    if (key == "oiio:ColorSpace") srgb = value == "sRGB";
    png_text t{};
    t.compression = PNG_TEXT_COMPRESSION_NONE;
    t.key = key.data();
    t.text = value.data();
    t.text_length = value.size();
    texts.push_back(t);
  }
  File out{std::fopen(tmp.c_str(), "wb")};
  if (!out.f) input_error(path, "cannot write image: {}", std::strerror(errno));
  Writer w;
  w.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &w.errors, on_error, on_warning);
  if (!w.png) throw std::bad_alloc();
  w.info = png_create_info_struct(w.png);
  if (!w.info) throw std::bad_alloc();
  const bool ok = write_all(w, out.f, file, texts.data(), static_cast<int>(texts.size()), srgb);
  const bool closed = std::fclose(out.f) == 0;
  out.f = nullptr;
  if (!ok) input_error(path, "cannot write image: PNG: {}", w.errors.message);
  if (!closed) input_error(path, "cannot write image: {}", std::strerror(errno));
}

}  // namespace splat
