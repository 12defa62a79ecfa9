// Read-only access to HDF5 files (HDF5's C++ API): numeric datasets as
// doubles or bytes with their dimensions, and scalar strings. Every failure
// is an InputError naming the file and the dataset.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace mesoscan {

class Hdf5File {
 public:
  // Throws InputError for a missing, truncated or non-HDF5 file.
  explicit Hdf5File(const std::filesystem::path& path);
  ~Hdf5File();
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;

  const std::filesystem::path& path() const { return path_; }
  bool Has(const std::string& dataset) const;
  // A numeric dataset converted to double, C order; `dims` gets its shape.
  std::vector<double> ReadDoubles(
      const std::string& dataset,
      std::vector<std::size_t>* dims = nullptr) const;
  // A numeric dataset of 8-bit unsigned values.
  std::vector<uint8_t> ReadBytes(const std::string& dataset,
                                 std::vector<std::size_t>* dims) const;
  // A scalar string (fixed or variable length).
  std::string ReadString(const std::string& dataset) const;
  // A scalar number.
  double ReadScalar(const std::string& dataset) const;

  // "<file>: <dataset>: <problem>": the message bad data gets.
  std::string Where(const std::string& dataset) const;

 private:
  struct Impl;
  std::filesystem::path path_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mesoscan
