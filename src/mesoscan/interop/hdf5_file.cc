#include "mesoscan/interop/hdf5_file.h"

#include <H5Cpp.h>

#include "mesoscan/util/error.h"

namespace mesoscan {

struct Hdf5File::Impl {
  H5::H5File file;
};

namespace {

// HDF5 prints its error stack by default; messages here say what failed.
void QuietHdf5() {
  static const bool quiet = [] {
    H5::Exception::dontPrint();
    return true;
  }();
  (void)quiet;
}

}  // namespace

Hdf5File::Hdf5File(const std::filesystem::path& path) : path_(path) {
  QuietHdf5();
  Require(std::filesystem::exists(path), path.string(), "no such file");
  bool is_hdf5 = false;
  try {
    is_hdf5 = H5::H5File::isHdf5(path.string());
  } catch (const H5::Exception&) {
  }
  Require(is_hdf5, path.string(), "not an HDF5 file (or truncated)");
  try {
    impl_ =
        std::make_unique<Impl>(Impl{H5::H5File(path.string(), H5F_ACC_RDONLY)});
  } catch (const H5::Exception& e) {
    throw InputError(path.string() + ": cannot open as HDF5 (" +
                     e.getDetailMsg() + "); truncated?");
  }
}

Hdf5File::~Hdf5File() = default;

std::string Hdf5File::Where(const std::string& dataset) const {
  return path_.string() + ": " + dataset;
}

bool Hdf5File::Has(const std::string& dataset) const {
  // Each link on the way must exist (H5Lexists fails on a missing parent).
  std::size_t pos = 0;
  while (true) {
    pos = dataset.find('/', pos + 1);
    const std::string prefix = dataset.substr(0, pos);
    try {
      if (!impl_->file.nameExists(prefix)) return false;
    } catch (const H5::Exception&) {
      return false;
    }
    if (pos == std::string::npos) return true;
  }
}

namespace {

template <typename T>
std::vector<T> ReadNumeric(const H5::H5File& file, const std::string& where,
                           const std::string& dataset,
                           const H5::PredType& memory_type,
                           std::vector<std::size_t>* dims) {
  try {
    const H5::DataSet set = file.openDataSet(dataset);
    Require(set.getTypeClass() == H5T_INTEGER ||
                set.getTypeClass() == H5T_FLOAT ||
                set.getTypeClass() == H5T_ENUM,
            where, "is not numeric");
    const H5::DataSpace space = set.getSpace();
    const int rank = space.getSimpleExtentNdims();
    std::vector<hsize_t> extent(std::max(rank, 0));
    if (rank > 0) space.getSimpleExtentDims(extent.data());
    std::size_t count = 1;
    for (hsize_t e : extent) count *= e;
    Require(count < (std::size_t{1} << 31), where, "is too large");
    if (dims) dims->assign(extent.begin(), extent.end());
    std::vector<T> values(count);
    if (count > 0) set.read(values.data(), memory_type);
    return values;
  } catch (const H5::Exception& e) {
    throw InputError(where + ": cannot read (" + e.getDetailMsg() + ")");
  }
}

}  // namespace

std::vector<double> Hdf5File::ReadDoubles(
    const std::string& dataset, std::vector<std::size_t>* dims) const {
  Require(Has(dataset), Where(dataset), "missing dataset");
  return ReadNumeric<double>(impl_->file, Where(dataset), dataset,
                             H5::PredType::NATIVE_DOUBLE, dims);
}

std::vector<uint8_t> Hdf5File::ReadBytes(const std::string& dataset,
                                         std::vector<std::size_t>* dims) const {
  Require(Has(dataset), Where(dataset), "missing dataset");
  return ReadNumeric<uint8_t>(impl_->file, Where(dataset), dataset,
                              H5::PredType::NATIVE_UINT8, dims);
}

double Hdf5File::ReadScalar(const std::string& dataset) const {
  std::vector<std::size_t> dims;
  const std::vector<double> v = ReadDoubles(dataset, &dims);
  Require(v.size() == 1, Where(dataset), "must be one number");
  return v[0];
}

std::string Hdf5File::ReadString(const std::string& dataset) const {
  Require(Has(dataset), Where(dataset), "missing dataset");
  try {
    const H5::DataSet set = impl_->file.openDataSet(dataset);
    Require(set.getTypeClass() == H5T_STRING, Where(dataset),
            "is not a string");
    std::string value;
    set.read(value, set.getStrType());
    return value;
  } catch (const H5::Exception& e) {
    throw InputError(Where(dataset) + ": cannot read (" + e.getDetailMsg() +
                     ")");
  }
}

}  // namespace mesoscan
