// NumPy .npy arrays (version 1.0/2.0, little endian, C order): the exchange
// format for normal maps and height maps.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace mesoscan {

struct NpyArray {
  std::vector<std::size_t> shape;
  std::vector<float> values;  // converted to float32, C order
};

// Reads float32, float64, uint8, uint16, int16 or int32 arrays. Throws
// InputError naming `path` for a bad header, an unsupported dtype, a Fortran
// order array or a truncated file.
NpyArray ReadNpy(const std::filesystem::path& path);

// Writes a float32 array atomically.
void WriteNpy(const std::filesystem::path& path,
              const std::vector<std::size_t>& shape, const float* values);

}  // namespace mesoscan
