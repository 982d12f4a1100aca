#include "mesh/io/ply_file.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "core/base/error.hpp"

namespace splat {

namespace {

bool parse_type(const std::string& name, PlyType& t) {
  static const std::map<std::string, PlyType> types = {
      {"char", PlyType::int8},      {"int8", PlyType::int8},       {"uchar", PlyType::uint8},
      {"uint8", PlyType::uint8},    {"short", PlyType::int16},     {"int16", PlyType::int16},
      {"ushort", PlyType::uint16},  {"uint16", PlyType::uint16},   {"int", PlyType::int32},
      {"int32", PlyType::int32},    {"uint", PlyType::uint32},     {"uint32", PlyType::uint32},
      {"float", PlyType::float32},  {"float32", PlyType::float32}, {"double", PlyType::float64},
      {"float64", PlyType::float64}};
  const auto it = types.find(name);
  if (it == types.end()) return false;
  t = it->second;
  return true;
}

int type_size(PlyType t) {
  switch (t) {
    case PlyType::int8:
    case PlyType::uint8:
      return 1;
    case PlyType::int16:
    case PlyType::uint16:
      return 2;
    case PlyType::int32:
    case PlyType::uint32:
    case PlyType::float32:
      return 4;
    case PlyType::float64:
      return 8;
  }
  return 0;
}

enum class PlyFormat { ascii, little, big };

std::string format_name(PlyFormat f) {
  return f == PlyFormat::ascii    ? "ply ascii"
         : f == PlyFormat::little ? "ply binary_little_endian"
                                  : "ply binary_big_endian";
}

// What the header declares (the public PlyFile) and what reading its body needs besides.
struct PlyHeader {
  PlyFile file;
  PlyFormat format = PlyFormat::ascii;
  int body_line = 0;  ///< the first line after end_header (ASCII)
};

// The header, line by line, each error naming its line. Under PlyHeaderRule::words each line
// also holds exactly its kind's words and an element's count fits in the file (PlyHeaderRule).
PlyHeader parse_ply_header(const std::string& path, std::istream& in, PlyHeaderRule rule) {
  const bool words_rule = rule == PlyHeaderRule::words;
  PlyHeader h;
  std::string line;
  bool format = false;
  auto bad = [&](const std::string& where, const std::string& what) {
    input_error(where, "malformed PLY header: {}", what);
  };
  for (int n = 1; n <= 100000 && std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back(), h.file.crlf = true;
    h.file.lines.push_back({n, line});
    const std::string where = fmt::format("{}:{}", path, n);
    std::istringstream words(line);
    std::string key, rest;
    words >> key;
    if (n == 1) {
      if (words_rule ? line != "ply" : key != "ply")
        input_error(where, "not a PLY file (its first line is not 'ply')");
      continue;
    }
    if (key.empty() || key == "comment") continue;
    if (key == "obj_info") {
      if (words_rule)
        for (std::string w; words >> w;)
          if (is_ply_keyword(w)) bad(where, fmt::format("obj_info holds the keyword '{}'", w));
      continue;
    }
    if (key == "end_header") {
      if (!format || h.file.elements.empty()) bad(where, "no format or no element before end_header");
      h.body_line = n + 1;
      h.file.body = static_cast<long long>(in.tellg());
      h.file.format = format_name(h.format);
      return h;
    }
    if (key == "format") {
      if (format) bad(where, "a second format line");
      std::string kind, version;
      words >> kind >> version;
      if (kind == "ascii")
        h.format = PlyFormat::ascii;
      else if (kind == "binary_little_endian")
        h.format = PlyFormat::little;
      else if (kind == "binary_big_endian")
        h.format = PlyFormat::big;
      else
        bad(where, fmt::format("unknown format '{}'", kind));
      if (version != "1.0") bad(where, fmt::format("version '{}' (only 1.0 exists)", version));
      if (words_rule && words >> rest) bad(where, fmt::format("'{}' after the format line's version", rest));
      format = true;
    } else if (key == "element") {
      PlyElement e;
      if (!format || !(words >> e.name >> e.count) || e.count < 0 ||
          (words_rule && e.count > static_cast<long long>(std::filesystem::file_size(path))))
        bad(where, "expected 'element NAME COUNT' after the format line, a count of 0 or more");
      if (words_rule && words >> rest) bad(where, fmt::format("'{}' after the element's count", rest));
      for (const PlyElement& seen : h.file.elements)
        if (seen.name == e.name) bad(where, fmt::format("a second '{}' element", e.name));
      h.file.elements.push_back(e);
    } else if (key == "property") {
      if (h.file.elements.empty()) bad(where, "a property before any element");
      PlyProperty p;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type;
        words >> count_type >> type;
        p.list = true;
        if (!parse_type(count_type, p.count_type)) bad(where, fmt::format("unknown type '{}'", count_type));
      }
      if (!parse_type(type, p.type)) bad(where, fmt::format("unknown type '{}'", type));
      if (!(words >> p.name) || (words_rule && words >> rest)) bad(where, "expected 'property TYPE NAME'");
      h.file.elements.back().properties.push_back(p);
    } else if (!std::isalpha(static_cast<unsigned char>(key[0]))) {
      bad(where, fmt::format("unknown keyword '{}'", key));
    }
    // else a line of no keyword ("Created by ..." from some exporters), skipped as other readers do
  }
  input_error(path, "malformed PLY header: no end_header");
}

// A value of type T from its bytes b, widened to double.
template <class T>
double widened(const unsigned char* b) {
  T v;
  std::memcpy(&v, b, sizeof v);
  return static_cast<double>(v);
}

// One value of type t from its bytes b (already in the machine's order), widened to double.
double decode_binary(const unsigned char* b, PlyType t) {
  switch (t) {
    case PlyType::int8:
      return widened<int8_t>(b);
    case PlyType::uint8:
      return widened<uint8_t>(b);
    case PlyType::int16:
      return widened<int16_t>(b);
    case PlyType::uint16:
      return widened<uint16_t>(b);
    case PlyType::int32:
      return widened<int32_t>(b);
    case PlyType::uint32:
      return widened<uint32_t>(b);
    case PlyType::float32:
      return widened<float>(b);
    case PlyType::float64:
      return widened<double>(b);
  }
  return std::nan("");
}

// One value of type t from a binary body, widened to double.
double read_binary(std::istream& in, PlyType t, bool big_endian) {
  unsigned char b[8];
  const int n = type_size(t);
  in.read(reinterpret_cast<char*>(b), n);
  if (!in) return std::nan("");
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(b, b + n);
  return decode_binary(b, t);
}

// A binary element of scalar properties, its items read in blocks of rows (a value at a time,
// through the stream, was most of a capture's reading): each item's values into v, then item(i).
template <class Item>
void read_binary_items(const std::string& path, std::istream& in, bool big_endian, const PlyElement& e,
                       Item&& item, std::vector<double>& v) {
  std::vector<int> offset, size;
  int row = 0;
  for (const PlyProperty& p : e.properties)
    offset.push_back(row), size.push_back(type_size(p.type)), row += size.back();
  const bool swap = big_endian != (std::endian::native == std::endian::big);
  constexpr long long kRows = 4096;
  std::vector<unsigned char> block(static_cast<size_t>(std::min(e.count, kRows)) * row);
  for (long long first = 0; first < e.count; first += kRows) {
    const long long rows = std::min(kRows, e.count - first);
    in.read(reinterpret_cast<char*>(block.data()), static_cast<std::streamsize>(rows * row));
    const long long whole = in.gcount() / row;
    for (long long r = 0; r < rows; ++r) {
      if (r >= whole)
        input_error(path, "the PLY body ends at {} {} of the {} its header counts", e.name, first + r,
                    e.count);
      unsigned char* at = block.data() + r * row;
      for (size_t k = 0; k < v.size(); ++k) {
        unsigned char* b = at + offset[k];
        if (swap) std::reverse(b, b + size[k]);
        v[k] = decode_binary(b, e.properties[k].type);
      }
      item(first + r);
    }
  }
}

// The body's values one at a time, ASCII or binary, with the place of the last one read for
// messages; false when the body ends (a count past the data).
class PlyBody {
 public:
  PlyBody(const std::string& path, std::istream& in, const PlyHeader& h)
      : m_path(path), m_in(in), m_format(h.format), m_line(h.body_line - 1) {}
  bool next(PlyType t, double& v) {
    if (m_format != PlyFormat::ascii) {
      v = read_binary(m_in, t, m_format == PlyFormat::big);
      return static_cast<bool>(m_in);
    }
    std::string word;
    while (!(m_words >> word)) {
      std::string line;
      if (!std::getline(m_in, line)) return false;
      ++m_line;
      m_words = std::istringstream(line);
    }
    char* end = nullptr;
    v = std::strtod(word.c_str(), &end);
    if (*end != '\0') input_error(where(), "'{}' is not a number", word);
    return true;
  }
  std::string where() const {
    return m_format == PlyFormat::ascii ? fmt::format("{}:{}", m_path, m_line) : m_path;
  }
  bool binary() const { return m_format != PlyFormat::ascii; }
  /// Past `count` items of `size` bytes of a binary body; false when it ends before them.
  bool skip(long long count, long long size) {
    const auto at = m_in.tellg();
    m_in.seekg(0, std::ios::end);
    const long long left = static_cast<long long>(m_in.tellg() - at);
    const bool fits = count <= left / std::max(size, 1LL);  // no product: it may overflow
    m_in.seekg(at + static_cast<std::streamoff>(fits ? count * size : left));
    return fits;
  }

 private:
  const std::string& m_path;
  std::istream& m_in;
  PlyFormat m_format;
  int m_line;
  std::istringstream m_words;
};

// Reads past element e's items, returning the most entries one item's list holds (0 where it
// has none); a list count past the body or over 10^6 is refused.
long long skip_element(PlyBody& body, const PlyElement& e) {
  long long longest = 0;
  if (e.properties.empty()) return 0;  // items of no bytes: nothing to skip
  if (body.binary() &&
      std::none_of(e.properties.begin(), e.properties.end(), [](const PlyProperty& p) { return p.list; })) {
    long long row = 0;  // items of one size: skipped whole
    for (const PlyProperty& p : e.properties) row += type_size(p.type);
    if (!body.skip(e.count, row)) input_error(body.where(), "the PLY body ends inside element '{}'", e.name);
    return 0;
  }
  for (long long item = 0; item < e.count; ++item)
    for (const PlyProperty& p : e.properties) {
      double count = 1, v = 0;
      if (p.list && (!body.next(p.count_type, count) || !(count >= 0 && count <= 1e6)))
        input_error(body.where(), "element '{}' {}: a list count past the body or out of range", e.name,
                    item);
      if (p.list) longest = std::max(longest, static_cast<long long>(count));
      for (long long c = 0; c < static_cast<long long>(count); ++c)
        if (!body.next(p.type, v)) input_error(body.where(), "the PLY body ends inside element '{}'", e.name);
    }
  return longest;
}

}  // namespace

bool is_ply_keyword(const std::string& w) {
  return w == "ply" || w == "format" || w == "element" || w == "property" || w == "comment" ||
         w == "obj_info" || w == "end_header";
}

const PlyElement* PlyFile::find(const std::string& name) const {
  for (const PlyElement& e : elements)
    if (e.name == name) return &e;
  return nullptr;
}

int PlyElement::column(const std::string& property) const {
  for (size_t i = 0; i < properties.size(); ++i)
    if (properties[i].name == property) return static_cast<int>(i);
  return -1;
}

PlyFile read_ply_header(const std::string& path, const std::string& what, PlyHeaderRule rule) {
  std::ifstream in(path, std::ios::binary);
  if (!in) input_error(path, "cannot read the {}", what);
  return parse_ply_header(path, in, rule).file;
}

void read_ply_elements(
    const std::string& path, const std::string& what,
    const std::function<std::vector<bool>(const PlyFile&)>& on_header,
    const std::function<void(size_t, const std::vector<double>&, const std::string&)>& on_item) {
  std::ifstream in(path, std::ios::binary);
  if (!in) input_error(path, "cannot read the {}", what);
  const PlyHeader h = parse_ply_header(path, in, PlyHeaderRule::lines);
  const PlyFile& file = h.file;
  // Each count is checked against the bytes left before anything is reserved.
  const auto bytes = static_cast<long long>(std::filesystem::file_size(path));
  for (const PlyElement& e : file.elements)
    if (e.count > bytes && !e.properties.empty())
      input_error(path, "the header's {} items of element '{}' cannot fit in a file of {} bytes", e.count,
                  e.name, bytes);
  const std::vector<bool> wanted = on_header(file);
  size_t last = 0;
  for (size_t i = 0; i < wanted.size() && i < file.elements.size(); ++i)
    if (wanted[i]) last = i + 1;
  PlyBody body(path, in, h);
  for (size_t ei = 0; ei < last; ++ei) {
    const PlyElement& e = file.elements[ei];
    if (!wanted[ei]) {
      skip_element(body, e);
      continue;
    }
    for (const PlyProperty& p : e.properties)
      if (p.list) input_error(path, "the {} element's property '{}' is a list", e.name, p.name);
    std::vector<double> v(e.properties.size());
    if (h.format != PlyFormat::ascii) {
      read_binary_items(
          path, in, h.format == PlyFormat::big, e,
          [&](long long i) { on_item(ei, v, fmt::format("{}: {} {}", path, e.name, i)); }, v);
      continue;
    }
    for (long long i = 0; i < e.count; ++i) {
      for (size_t k = 0; k < v.size(); ++k)
        if (!body.next(e.properties[k].type, v[k]))
          input_error(body.where(), "the PLY body ends at {} {} of the {} its header counts", e.name, i,
                      e.count);
      on_item(ei, v, fmt::format("{}: {} {}", body.where(), e.name, i));
    }
  }
}

void read_ply_vertices(const std::string& path, const std::string& what,
                       const std::function<void(const PlyVertices&)>& on_header,
                       const std::function<void(const std::vector<double>&, const std::string&)>& on_vertex) {
  read_ply_elements(
      path, what,
      [&](const PlyFile& file) {
        const PlyElement* e = file.find("vertex");
        if (!e) input_error(path, "the PLY file has no vertex element");
        on_header({file.format, e->count, e->properties});
        std::vector<bool> wanted(file.elements.size(), false);
        wanted[e - file.elements.data()] = true;
        return wanted;
      },
      [&](size_t, const std::vector<double>& v, const std::string& where) { on_vertex(v, where); });
}

long long ply_longest_list(const std::string& path, const std::string& name) {
  std::ifstream in(path, std::ios::binary);
  if (!in) input_error(path, "cannot read the PLY file");
  const PlyHeader h = parse_ply_header(path, in, PlyHeaderRule::lines);
  PlyBody body(path, in, h);
  for (const PlyElement& e : h.file.elements) {
    const long long longest = skip_element(body, e);
    if (e.name == name) return longest;
  }
  return 0;
}

}  // namespace splat
