// A reader of the part of OpenCV's FileStorage format that calibration files
// use (what OpenCV's calibration sample writes): top-level numbers and
// strings, and `opencv-matrix` nodes (rows, cols, dt, data), in YAML or XML.
// OpenCV's own parsers (Debian's 4.6) are not safe on malformed files: a
// fuzzer made them read address 0 and loop forever on a 60-byte file.
// XML goes through pugixml; YAML is read line by line.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace mesoscan {

struct StorageMatrix {
  int rows = 0, cols = 0;
  std::vector<double> data;  // row-major, rows * cols values
};

struct OpenCvStorage {
  std::map<std::string, std::string> scalars;  // top-level key -> text
  std::map<std::string, StorageMatrix> matrices;
};

// Throws InputError naming `path` for a file that is not FileStorage text
// (neither "%YAML" nor "<?xml" first, binary bytes, over 1 MB), a matrix
// whose data does not hold rows x cols numbers, or one of more than
// `max_values` values.
OpenCvStorage ReadOpenCvStorage(const std::filesystem::path& path,
                                int max_values = 1024);

}  // namespace mesoscan
