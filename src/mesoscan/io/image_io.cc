#include "mesoscan/io/image_io.h"

#include <cstring>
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

cv::Mat ReadUnchanged(const fs::path& path) {
  const std::string where = path.string();
  Require(fs::exists(path), where, "no such file");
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

}  // namespace

Plane<uint16_t> ReadIntensity(const fs::path& path) {
  return Intensity(ReadUnchanged(path));
}

Plane<uint16_t> DecodeIntensity(const std::vector<uint8_t>& encoded,
                                const std::string& where) {
  cv::Mat image;
  try {
    image = cv::imdecode(encoded, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
  }
  CheckDecoded(image, where);
  return Intensity(image);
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
