#include "mesoscan/io/image_io.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"

namespace mesoscan {
namespace fs = std::filesystem;
namespace {

void CheckDecoded(const cv::Mat& image, const std::string& where) {
  Require(!image.empty(), where,
          "cannot decode image (unreadable or truncated)");
  Require(image.depth() == CV_8U || image.depth() == CV_16U, where,
          "unsupported bit depth; use 8- or 16-bit images");
  Require(
      image.channels() == 1 || image.channels() == 3 || image.channels() == 4,
      where, "unsupported channel count " + std::to_string(image.channels()));
}

// A PNG's size, bit depth and colour type from its header (the IHDR chunk,
// first after the signature), from at least the file's first `n` bytes;
// false for any other file, or with fewer than 33 bytes.
struct PngHeader {
  uint32_t width = 0, height = 0;
  int depth = 0, colour_type = 0;
};
bool ReadPngHeader(const uint8_t* bytes, std::size_t n, PngHeader* header) {
  static const uint8_t kSignature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  if (n < 33 || std::memcmp(bytes, kSignature, 8) != 0 ||
      std::memcmp(bytes + 12, "IHDR", 4) != 0)
    return false;
  auto be32 = [&](int at) {
    return uint32_t{bytes[at]} << 24 | uint32_t{bytes[at + 1]} << 16 |
           uint32_t{bytes[at + 2]} << 8 | uint32_t{bytes[at + 3]};
  };
  header->width = be32(16);
  header->height = be32(20);
  header->depth = bytes[24];
  header->colour_type = bytes[25];
  return true;
}

// False for a PNG header that claims more pixels than a file of
// `file_bytes` can hold: deflate expands at most about 1032-fold, so a
// larger claim is a truncated or forged file, refused before any decoder
// allocates for it.
bool PngFitsItsBytes(const PngHeader& header, std::size_t file_bytes) {
  const int type = header.colour_type;
  const uint64_t channels = type == 2   ? 3
                            : type == 4 ? 2
                            : type == 6 ? 4
                                        : 1;  // 0, 3: one
  // Each row: a filter byte and its samples (at most 2^38 bytes); rows
  // compared by division, which cannot overflow.
  const uint64_t row_bytes =
      1 + (uint64_t{header.width} * channels * header.depth + 7) / 8;
  return header.height <= (1100 * uint64_t{file_bytes} + 4096) / row_bytes;
}

// Throws InputError naming `where` when `bytes` (the first `n` of the file,
// `file_bytes` in all) start a PNG header that PngFitsItsBytes refuses.
void RequirePngFitsItsBytes(const uint8_t* bytes, std::size_t n,
                            std::size_t file_bytes, const std::string& where) {
  PngHeader header;
  Require(
      !ReadPngHeader(bytes, n, &header) || PngFitsItsBytes(header, file_bytes),
      where,
      "is truncated or corrupt: its header claims more pixels than its " +
          std::to_string(file_bytes) + " bytes can hold");
}

cv::Mat ReadUnchanged(const fs::path& path) {
  const std::string where = path.string();
  Require(fs::exists(path), where, "no such file");
  {
    uint8_t header[33];
    std::ifstream in(path, std::ios::binary);
    in.read(reinterpret_cast<char*>(header), sizeof(header));
    std::error_code error;
    const auto size = fs::file_size(path, error);
    if (!error)
      RequirePngFitsItsBytes(header, static_cast<std::size_t>(in.gcount()),
                             size, where);
  }
  cv::Mat image;
  try {
    image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
  }
  CheckDecoded(image, where);
  return image;
}

void WriteMat(const fs::path& path, const cv::Mat& image) {
  WriteAtomically(path, [&](const fs::path& temp) {
    bool ok = false;
    try {
      ok = cv::imwrite(temp.string(), image);
    } catch (const cv::Exception&) {
    }
    Require(ok, path.string(), "cannot write image");
  });
}

}  // namespace

Plane<uint16_t> IntensityFromPixels(const void* pixels, int width, int height,
                                    std::size_t row_bytes, int channels,
                                    int bytes_per_channel) {
  MESO_CHECK(channels >= 1 &&
             (bytes_per_channel == 1 || bytes_per_channel == 2));
  Plane<uint16_t> out(width, height);
  const int ch = channels;
  for (int y = 0; y < height; ++y) {
    uint16_t* dst = out.Row(y);
    const auto* row = static_cast<const uint8_t*>(pixels) + y * row_bytes;
    // One channel: the mean of one value is itself (8 bits: scaled by 257).
    if (ch == 1 && bytes_per_channel == 2) {
      std::memcpy(dst, row, static_cast<std::size_t>(width) * 2);
    } else if (ch == 1) {
      for (int x = 0; x < width; ++x)
        dst[x] = static_cast<uint16_t>(row[x] * 257);
    } else if (bytes_per_channel == 1) {
      const uint8_t* src = row;
      for (int x = 0; x < width; ++x, src += ch) {
        const int v = src[0] + src[1] + src[2];
        dst[x] = static_cast<uint16_t>((v * 257 + 1) / 3);
      }
    } else {
      const auto* src = reinterpret_cast<const uint16_t*>(row);
      for (int x = 0; x < width; ++x, src += ch) {
        const int v = src[0] + src[1] + src[2];
        dst[x] = static_cast<uint16_t>((v + 1) / 3);
      }
    }
  }
  return out;
}

namespace {

Plane<uint16_t> Intensity(const cv::Mat& image) {
  return IntensityFromPixels(image.data, image.cols, image.rows, image.step,
                             image.channels(), image.depth() == CV_8U ? 1 : 2);
}

// The size of a 16-bit grey PNG from its header; false for any other file.
bool Grey16PngSize(const uint8_t* bytes, std::size_t n, int* width,
                   int* height) {
  PngHeader header;
  if (!ReadPngHeader(bytes, n, &header)) return false;
  const uint32_t w = header.width, h = header.height;
  // Sizes OpenCV would refuse (more than 2^30 pixels, its default limit)
  // are left to it: no plane is allocated for them first.
  if (w == 0 || h == 0 || uint64_t{w} * h > (uint64_t{1} << 30)) return false;
  if (header.depth != 16 || header.colour_type != 0) return false;
  *width = static_cast<int>(w);
  *height = static_cast<int>(h);
  return true;
}

// Intensity of the encoded image in `bytes`. A 16-bit grey PNG (a camera
// frame as mesoscan writes it) decodes straight into the plane: no decoded
// copy to allocate, touch and copy again.
Plane<uint16_t> DecodeIntensityBytes(const uint8_t* bytes, std::size_t n,
                                     const std::string& where) {
  Require(n > 0 && n < (std::size_t{1} << 31), where,
          "cannot decode image (unreadable or truncated)");
  RequirePngFitsItsBytes(bytes, n, n, where);
  const cv::Mat buffer(1, static_cast<int>(n), CV_8U,
                       const_cast<uint8_t*>(bytes));
  int w = 0, h = 0;
  if (Grey16PngSize(bytes, n, &w, &h)) {
    Plane<uint16_t> out(w, h);
    cv::Mat into(h, w, CV_16UC1, out.data());
    cv::Mat decoded;
    try {
      decoded = cv::imdecode(buffer, cv::IMREAD_UNCHANGED, &into);
    } catch (const cv::Exception&) {
    }
    if (!decoded.empty() &&
        decoded.data == reinterpret_cast<const uchar*>(out.data()))
      return out;
    CheckDecoded(decoded, where);  // decoded as another size or type
    return Intensity(decoded);
  }
  cv::Mat image;
  try {
    image = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
  }
  CheckDecoded(image, where);
  return Intensity(image);
}

}  // namespace

Plane<uint16_t> ReadIntensity(const fs::path& path) {
  const std::string where = path.string();
  Require(fs::exists(path), where, "no such file");
  std::unique_ptr<uint8_t[]> bytes;  // not zeroed: fread fills it
  std::size_t n = 0;
  std::FILE* f = std::fopen(where.c_str(), "rb");
  Require(f != nullptr, where, "cannot open for reading");
  bool ok = std::fseek(f, 0, SEEK_END) == 0;
  const long size = ok ? std::ftell(f) : -1;
  ok = ok && size >= 0 && std::fseek(f, 0, SEEK_SET) == 0;
  if (ok) {
    n = static_cast<std::size_t>(size);
    bytes.reset(new uint8_t[n]);
    ok = std::fread(bytes.get(), 1, n, f) == n;
  }
  std::fclose(f);
  Require(ok, where, "cannot read the file");
  return DecodeIntensityBytes(bytes.get(), n, where);
}

Plane<uint16_t> DecodeIntensity(const std::vector<uint8_t>& encoded,
                                const std::string& where) {
  return DecodeIntensityBytes(encoded.data(), encoded.size(), where);
}

Plane<uint8_t> ReadMask(const fs::path& path) {
  const Plane<uint16_t> intensity = ReadIntensity(path);
  Plane<uint8_t> mask(intensity.width(), intensity.height());
  for (std::size_t i = 0; i < mask.size(); ++i)
    mask.data()[i] = intensity.data()[i] > 0 ? 255 : 0;
  return mask;
}

Plane<uint8_t> ReadGray8(const fs::path& path) {
  const Plane<uint16_t> intensity = ReadIntensity(path);
  Plane<uint8_t> gray(intensity.width(), intensity.height());
  for (std::size_t i = 0; i < gray.size(); ++i)
    gray.data()[i] = static_cast<uint8_t>((intensity.data()[i] + 128) / 257);
  return gray;
}

void ReadImageSize(const fs::path& path, int* width, int* height) {
  const cv::Mat image = ReadUnchanged(path);
  *width = image.cols;
  *height = image.rows;
}

void ReadRgb16(const fs::path& path, int* width, int* height,
               std::vector<uint16_t>* rgb) {
  cv::Mat image = ReadUnchanged(path);
  cv::Mat converted;
  if (image.channels() == 1)
    cv::cvtColor(image, converted, cv::COLOR_GRAY2RGB);
  else if (image.channels() == 4)
    cv::cvtColor(image, converted, cv::COLOR_BGRA2RGB);
  else
    cv::cvtColor(image, converted, cv::COLOR_BGR2RGB);
  if (converted.depth() == CV_8U) converted.convertTo(converted, CV_16U, 257.0);
  *width = converted.cols;
  *height = converted.rows;
  rgb->assign(converted.ptr<uint16_t>(0),
              converted.ptr<uint16_t>(0) + converted.total() * 3);
}

void WriteGray16(const fs::path& path, const Plane<uint16_t>& image) {
  cv::Mat m(image.height(), image.width(), CV_16UC1,
            const_cast<uint16_t*>(image.data()));
  WriteMat(path, m);
}

void WriteGray8(const fs::path& path, const Plane<uint8_t>& image) {
  cv::Mat m(image.height(), image.width(), CV_8UC1,
            const_cast<uint8_t*>(image.data()));
  WriteMat(path, m);
}

void WriteRgb16(const fs::path& path, int width, int height,
                const uint16_t* rgb) {
  cv::Mat m(height, width, CV_16UC3, const_cast<uint16_t*>(rgb)), bgr;
  cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
  WriteMat(path, bgr);
}

void WriteRgb8(const fs::path& path, int width, int height,
               const uint8_t* rgb) {
  cv::Mat m(height, width, CV_8UC3, const_cast<uint8_t*>(rgb)), bgr;
  cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
  WriteMat(path, bgr);
}

Plane<uint8_t> ToGray8(const Plane<uint16_t>& image) {
  Plane<uint8_t> out(image.width(), image.height());
  for (std::size_t i = 0; i < image.size(); ++i)
    out.data()[i] = static_cast<uint8_t>((image.data()[i] + 128) / 257);
  return out;
}

}  // namespace mesoscan
