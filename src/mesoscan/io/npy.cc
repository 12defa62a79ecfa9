#include "mesoscan/io/npy.h"

#include <cstring>
#include <fstream>
#include <regex>

#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"

namespace mesoscan {
namespace fs = std::filesystem;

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
  const std::string header = bytes.substr(offset, header_len);
  std::smatch m;
  Require(std::regex_search(header, m,
                            std::regex("'descr'\\s*:\\s*'([<>|=]?)(\\w\\d+)'")),
          where, "no dtype in .npy header");
  const std::string endian = m[1], dtype = m[2];
  Require(endian != ">", where, "big-endian .npy is not supported");
  Require(
      !std::regex_search(header, std::regex("'fortran_order'\\s*:\\s*True")),
      where, "Fortran-order .npy is not supported; save C order");
  Require(
      std::regex_search(header, m, std::regex("'shape'\\s*:\\s*\\(([^)]*)\\)")),
      where, "no shape in .npy header");
  NpyArray array;
  std::size_t count = 1;
  const std::string dims = m[1];
  const std::regex digits("\\d+");
  std::sregex_iterator it(dims.begin(), dims.end(), digits), end;
  for (; it != end; ++it) {
    array.shape.push_back(std::stoull(it->str()));
    count *= array.shape.back();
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
  for (std::size_t i = 0; i < count; ++i, p += item) {
    if (dtype == "f4") {
      float v;
      std::memcpy(&v, p, 4);
      array.values[i] = v;
    } else if (dtype == "f8") {
      double v;
      std::memcpy(&v, p, 8);
      array.values[i] = static_cast<float>(v);
    } else if (dtype == "i4") {
      int32_t v;
      std::memcpy(&v, p, 4);
      array.values[i] = static_cast<float>(v);
    } else if (dtype == "u2") {
      uint16_t v;
      std::memcpy(&v, p, 2);
      array.values[i] = v;
    } else if (dtype == "i2") {
      int16_t v;
      std::memcpy(&v, p, 2);
      array.values[i] = v;
    } else {
      array.values[i] = static_cast<unsigned char>(*p);
    }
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
