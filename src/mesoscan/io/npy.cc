#include "mesoscan/io/npy.h"

#include <cstring>
#include <fstream>
#include <string_view>

#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"

namespace mesoscan {
namespace fs = std::filesystem;
namespace {

constexpr std::size_t kMaxNpyHeader = 10000;
// 2^40 values: beyond any image, and count * 8 bytes cannot overflow.
constexpr std::size_t kMaxNpyValues = std::size_t{1} << 40;

}  // namespace

NpyArray ReadNpy(const fs::path& path) {
  const std::string where = path.string();
  const std::string bytes = ReadTextFile(path);
  Require(bytes.size() >= 10 && bytes.compare(0, 6, "\x93NUMPY") == 0, where,
          "not a .npy file");
  const int major = static_cast<unsigned char>(bytes[6]);
  std::size_t header_len = 0, offset = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(bytes[8]) |
                 (static_cast<unsigned char>(bytes[9]) << 8);
    offset = 10;
  } else {
    Require(bytes.size() >= 12, where, "truncated .npy header");
    for (int i = 0; i < 4; ++i)
      header_len |=
          static_cast<std::size_t>(static_cast<unsigned char>(bytes[8 + i]))
          << (8 * i);
    offset = 12;
  }
  Require(bytes.size() >= offset + header_len, where, "truncated .npy header");
  // NumPy itself refuses longer headers by default (max_header_size).
  Require(header_len <= kMaxNpyHeader, where,
          "a .npy header of " + std::to_string(header_len) +
              " bytes; at most " + std::to_string(kMaxNpyHeader));
  const std::string header = bytes.substr(offset, header_len);
  // The value after `key` in the header's dictionary, from its first
  // character on; empty when the key is missing.
  auto after = [&](const std::string& key) -> std::string_view {
    const std::size_t k = header.find("'" + key + "'");
    if (k == std::string::npos) return {};
    std::size_t v = header.find(':', k);
    if (v == std::string::npos) return {};
    ++v;
    while (v < header.size() && header[v] == ' ') ++v;
    return std::string_view(header).substr(v);
  };
  const std::string_view descr = after("descr");
  Require(descr.size() >= 2 && descr[0] == '\'', where,
          "no dtype in .npy header");
  const std::size_t close = descr.find('\'', 1);
  Require(close != std::string_view::npos, where, "no dtype in .npy header");
  std::string dtype(descr.substr(1, close - 1));
  std::string endian;
  if (!dtype.empty() && std::strchr("<>|=", dtype[0])) {
    endian = dtype.substr(0, 1);
    dtype.erase(0, 1);
  }
  Require(endian != ">", where, "big-endian .npy is not supported");
  Require(after("fortran_order").substr(0, 4) != "True", where,
          "Fortran-order .npy is not supported; save C order");
  const std::string_view shape = after("shape");
  Require(!shape.empty() && shape[0] == '(', where, "no shape in .npy header");
  const std::size_t end = shape.find(')');
  Require(end != std::string_view::npos, where, "no shape in .npy header");
  NpyArray array;
  std::size_t count = 1;
  for (std::size_t c = 1; c < end;) {
    if (shape[c] < '0' || shape[c] > '9') {
      Require(shape[c] == ',' || shape[c] == ' ', where,
              "the .npy shape is not a tuple of sizes");
      ++c;
      continue;
    }
    std::size_t d = 0;
    for (; c < end && shape[c] >= '0' && shape[c] <= '9'; ++c) {
      Require(d <= kMaxNpyValues / 10, where, "a .npy of too many values");
      d = d * 10 + static_cast<std::size_t>(shape[c] - '0');
    }
    array.shape.push_back(d);
    Require(d == 0 || count <= kMaxNpyValues / d, where,
            "a .npy of too many values");
    count *= d;
  }
  Require(!array.shape.empty(), where, "scalar .npy where an array is needed");
  std::size_t item = 0;
  if (dtype == "f4" || dtype == "i4")
    item = 4;
  else if (dtype == "f8")
    item = 8;
  else if (dtype == "u2" || dtype == "i2")
    item = 2;
  else if (dtype == "u1")
    item = 1;
  Require(item > 0, where, "unsupported dtype '" + dtype + "'");
  const std::size_t data = offset + header_len;
  Require(bytes.size() >= data + count * item, where,
          "truncated: expected " + std::to_string(count * item) +
              " data bytes, found " + std::to_string(bytes.size() - data));
  array.values.resize(count);
  const char* p = bytes.data() + data;
  // One conversion loop per dtype (little endian, as the header says).
  auto convert = [&](auto type_tag) {
    using T = decltype(type_tag);
    for (std::size_t i = 0; i < count; ++i, p += sizeof(T)) {
      T v;
      std::memcpy(&v, p, sizeof(T));
      array.values[i] = static_cast<float>(v);
    }
  };
  // (memcpy may not be given the null data of an empty vector.)
  if (count > 0) {
    if (dtype == "f4")
      std::memcpy(array.values.data(), p, count * 4);
    else if (dtype == "f8")
      convert(double{});
    else if (dtype == "i4")
      convert(int32_t{});
    else if (dtype == "u2")
      convert(uint16_t{});
    else if (dtype == "i2")
      convert(int16_t{});
    else
      convert(uint8_t{});
  }
  return array;
}

void WriteNpy(const fs::path& path, const std::vector<std::size_t>& shape,
              const float* values) {
  std::string dims;
  std::size_t count = 1;
  for (std::size_t d : shape) {
    dims += std::to_string(d) + ",";
    count *= d;
  }
  if (shape.size() > 1) dims.pop_back();
  std::string header =
      "{'descr': '<f4', 'fortran_order': False, 'shape': (" + dims + "), }";
  // Pad so that the data starts on a 64-byte boundary, as NumPy does.
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string bytes = "\x93NUMPY";
  bytes += static_cast<char>(1);
  bytes += static_cast<char>(0);
  bytes += static_cast<char>(header.size() & 0xff);
  bytes += static_cast<char>((header.size() >> 8) & 0xff);
  bytes += header;
  bytes.append(reinterpret_cast<const char*>(values), count * sizeof(float));
  WriteTextFile(path, bytes);
}

}  // namespace mesoscan
