#pragma once
/// Blender files of the tests' own making. A .blend is Blender's memory written out: file blocks,
/// each the bytes of some structs at the address they had, and a catalogue (SDNA) naming every
/// struct's fields and types, by which a reader finds a field and follows a pointer to the block
/// at its address. Assimp's importer reads a field by its name in that catalogue, so a file needs
/// only the structs and fields it reads: this writes a catalogue of those and their blocks, as a
/// 64-bit little-endian Blender 2.48 would (pointers of 8 bytes, header "BLENDER-v248").

#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace splat::test {

/// The bytes of one struct, filled in its fields' order.
class BlendRecord {
 public:
  template <class T>
  BlendRecord& put(T v) {
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof(T));
    return *this;
  }
  BlendRecord& pointer(uint64_t address) { return put(address); }
  /// A char array of n, the string and zeros after it.
  BlendRecord& chars(const std::string& s, size_t n) {
    for (size_t i = 0; i < n; ++i) bytes.push_back(i < s.size() ? static_cast<uint8_t>(s[i]) : 0);
    return *this;
  }
  BlendRecord& append(const BlendRecord& r) {
    bytes.insert(bytes.end(), r.bytes.begin(), r.bytes.end());
    return *this;
  }
  std::vector<uint8_t> bytes;
};

class BlendFile {
 public:
  struct Field {
    std::string type, name;  ///< "float", "co[3]"; a pointer's name starts with '*': "*mvert"
  };

  /// A struct of the catalogue, of these fields in this order.
  void define(const std::string& name, const std::vector<Field>& fields) {
    structs_.push_back({name, fields});
    size_[name] = 0;
    for (const Field& f : fields) size_[name] += field_size(f);
  }
  size_t size_of(const std::string& name) const { return size_.at(name); }

  /// A block of `count` structs of `type` (a pointer array's type may be any), with code "SC",
  /// "OB", "ME", "MA" or "DATA". Returns the address pointers to it hold.
  uint64_t block(const std::string& code, const std::string& type, const std::vector<uint8_t>& data,
                 int count) {
    const uint64_t address = next_address_;
    next_address_ += (data.size() + 0xfff) & ~uint64_t{0xfff};
    next_address_ += 0x1000;
    blocks_.push_back({code, address, struct_index(type), count, data});
    return address;
  }

  /// The file: header, the blocks, the catalogue (DNA1), ENDB.
  std::string bytes() const {
    std::string out = "BLENDER-v248";
    for (const Block& b : blocks_) put_block(out, b.code, b.address, b.sdna, b.count, b.data);
    put_block(out, "DNA1", 0, 0, 1, catalogue());
    put_block(out, "ENDB", 0, 0, 0, {});
    return out;
  }

 private:
  struct Struct {
    std::string name;
    std::vector<Field> fields;
  };
  struct Block {
    std::string code;
    uint64_t address;
    int sdna, count;
    std::vector<uint8_t> data;
  };

  static inline const std::map<std::string, int> kPrimitive = {
      {"char", 1}, {"short", 2}, {"int", 4}, {"float", 4}, {"void", 0}};

  size_t field_size(const Field& f) const {
    if (f.name[0] == '*') return 8;
    size_t size = kPrimitive.count(f.type) ? kPrimitive.at(f.type) : size_.at(f.type);
    for (size_t at = f.name.find('['); at != std::string::npos; at = f.name.find('[', at + 1))
      size *= std::stoul(f.name.substr(at + 1));
    return size;
  }
  int struct_index(const std::string& type) const {
    for (size_t i = 0; i < structs_.size(); ++i)
      if (structs_[i].name == type) return static_cast<int>(i);
    throw std::runtime_error("BlendFile: no struct " + type);
  }

  template <class T>
  static void put(std::string& out, T v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  static void put_block(std::string& out, const std::string& code, uint64_t address, int sdna, int count,
                        std::vector<uint8_t> data) {
    data.resize((data.size() + 3) & ~size_t{3}, 0);  // every block starts 4-aligned, as the catalogue must
    out.append(code);
    out.append(4 - code.size(), '\0');
    put(out, static_cast<int32_t>(data.size()));
    put(out, address);
    put(out, static_cast<int32_t>(sdna));
    put(out, static_cast<int32_t>(count));
    out.append(data.begin(), data.end());
  }

  // SDNA: the field names, the type names, their lengths, and each struct as its type and its
  // fields' (type, name) pairs, every table 4-aligned.
  std::vector<uint8_t> catalogue() const {
    std::vector<std::string> names, types;
    std::map<std::string, int> name_at, type_at;
    auto type_index = [&](const std::string& t) {
      if (!type_at.count(t)) type_at[t] = static_cast<int>(types.size()), types.push_back(t);
      return type_at[t];
    };
    for (const auto& [t, size] : kPrimitive) type_index(t);
    for (const Struct& s : structs_) type_index(s.name);
    for (const Struct& s : structs_)
      for (const Field& f : s.fields) {
        if (!kPrimitive.count(f.type) && !size_.count(f.type))
          throw std::runtime_error("BlendFile: a field of undefined type " + f.type);
        if (!name_at.count(f.name)) name_at[f.name] = static_cast<int>(names.size()), names.push_back(f.name);
      }
    BlendRecord r;
    auto align = [&] {
      while (r.bytes.size() % 4) r.bytes.push_back(0);
    };
    auto words = [&](const std::vector<std::string>& list) {
      r.put(static_cast<int32_t>(list.size()));
      for (const std::string& w : list) r.chars(w, w.size() + 1);
      align();
    };
    r.chars("SDNANAME", 8);
    words(names);
    r.chars("TYPE", 4);
    words(types);
    r.chars("TLEN", 4);
    for (const std::string& t : types)
      r.put(static_cast<int16_t>(kPrimitive.count(t) ? kPrimitive.at(t) : size_.at(t)));
    align();
    r.chars("STRC", 4);
    r.put(static_cast<int32_t>(structs_.size()));
    for (const Struct& s : structs_) {
      r.put(static_cast<int16_t>(type_at.at(s.name))).put(static_cast<int16_t>(s.fields.size()));
      for (const Field& f : s.fields)
        r.put(static_cast<int16_t>(type_index(f.type))).put(static_cast<int16_t>(name_at.at(f.name)));
    }
    return r.bytes;
  }

  std::vector<Struct> structs_;
  std::map<std::string, size_t> size_;
  std::vector<Block> blocks_;
  uint64_t next_address_ = 0x10000;
};

}  // namespace splat::test
