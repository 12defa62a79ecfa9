// Reading captures and writing 8/16-bit images. Captures become intensity
// planes I = (R+G+B)/3 (thesis eq. 3.3) on a 16-bit scale: 8-bit inputs are
// multiplied by 257 so that both depths share thresholds.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mesoscan/util/image.h"

namespace mesoscan {

// Intensity (mean of the colour channels) on the 16-bit scale (8-bit values
// times 257) of 1-, 3- or 4-channel pixels of 8 or 16 bits: a camera frame.
Plane<uint16_t> IntensityFromPixels(const void* pixels, int width, int height,
                                    std::size_t row_bytes, int channels,
                                    int bytes_per_channel);

// ReadIntensity for an encoded image in memory (PNG, TIFF, JPEG): a photo
// downloaded from a camera; `where` names it in errors.
Plane<uint16_t> DecodeIntensity(const std::vector<uint8_t>& encoded,
                                const std::string& where);

// Reads an 8- or 16-bit grey, RGB or RGBA PNG/TIFF (any format OpenCV reads).
// Throws InputError naming `path` when unreadable or of another depth.
Plane<uint16_t> ReadIntensity(const std::filesystem::path& path);

// A photo as 8-bit grey (the intensity scaled down), for target detectors.
Plane<uint8_t> ReadGray8(const std::filesystem::path& path);

// A mask image (any depth or channels): 255 where the intensity is not zero.
Plane<uint8_t> ReadMask(const std::filesystem::path& path);

// Width and height without decoding the pixels (header only where possible).
void ReadImageSize(const std::filesystem::path& path, int* width, int* height);

// Atomic writers; the format follows the extension (.png, .tif).
void WriteGray16(const std::filesystem::path& path,
                 const Plane<uint16_t>& image);
void WriteGray8(const std::filesystem::path& path, const Plane<uint8_t>& image);
// Interleaved RGB, 3 values per pixel, row-major, width*height*3 elements.
void WriteRgb16(const std::filesystem::path& path, int width, int height,
                const uint16_t* rgb);
// 16-bit scale to 8 bits (value / 257, rounded).
Plane<uint8_t> ToGray8(const Plane<uint16_t>& image);

void WriteRgb8(const std::filesystem::path& path, int width, int height,
               const uint8_t* rgb);
// Reads an interleaved RGB image as 16-bit (8-bit inputs are scaled by 257).
void ReadRgb16(const std::filesystem::path& path, int* width, int* height,
               std::vector<uint16_t>* rgb);

}  // namespace mesoscan
