// The SOFAST import, structure-aware: HDF5's own byte-level parser is not
// mesoscan's (and is not hardened against hostile files), so the input
// decides what a valid HDF5 file holds instead. Starting from the real
// measurement in MESOSCAN_SOFAST_DATA (../shared/data/opencsp-sofast-facet by
// default), each input deletes datasets, gives them new shapes, or
// overwrites values (NaN, infinities, negatives, huge) in any of the five
// files and the facet JSON, then imports.
#include <H5Cpp.h>
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdlib>
#include <limits>

#include "fuzz_common.h"
#include "mesoscan/interop/sofast_import.h"

namespace {
namespace fs = std::filesystem;
using mesoscan::SofastFiles;

fs::path DataDir() {
  if (const char* d = std::getenv("MESOSCAN_SOFAST_DATA")) return d;
  return fs::path(MESOSCAN_SHARED_DATA) / "opencsp-sofast-facet";
}

const char* const kFiles[] = {"measurement_facet.h5",
                              "camera_sofast_downsampled.h5",
                              "display_distorted_2d.h5",
                              "spatial_orientation.h5", "image_calibration.h5"};

// Every numeric dataset of every file, found once.
struct Dataset {
  int file;
  std::string name;
};
std::vector<Dataset>& Datasets() {
  static std::vector<Dataset> all;
  return all;
}

// Every dataset below `group`, by full path.
void ListDatasets(const H5::Group& group, const std::string& prefix,
                  std::vector<std::string>* out) {
  for (hsize_t i = 0; i < group.getNumObjs(); ++i) {
    const std::string name = group.getObjnameByIdx(i);
    const H5O_type_t type = group.childObjType(name);
    if (type == H5O_TYPE_DATASET) out->push_back(prefix + name);
    if (type == H5O_TYPE_GROUP)
      ListDatasets(group.openGroup(name), prefix + name + "/", out);
  }
}

double FuzzedValue(FuzzedDataProvider* in) {
  constexpr double kSpecial[] = {std::numeric_limits<double>::quiet_NaN(),
                                 std::numeric_limits<double>::infinity(),
                                 -std::numeric_limits<double>::infinity(),
                                 0.0,
                                 -1.0,
                                 1e300,
                                 -1e300,
                                 1e-300,
                                 255,
                                 256};
  if (in->ConsumeBool()) return in->PickValueInArray(kSpecial);
  return in->ConsumeFloatingPoint<double>();
}

// One change to `file`'s dataset `name`.
void Mutate(const fs::path& file, const std::string& name,
            FuzzedDataProvider* in) {
  H5::H5File f(file.string(), H5F_ACC_RDWR);
  H5::DataSet set = f.openDataSet(name);
  const H5::DataSpace space = set.getSpace();
  const int rank = space.getSimpleExtentNdims();
  std::vector<hsize_t> dims(std::max(rank, 0));
  if (rank > 0) space.getSimpleExtentDims(dims.data());
  hsize_t count = 1;
  for (hsize_t d : dims) count *= d;
  const bool numeric =
      set.getTypeClass() == H5T_INTEGER || set.getTypeClass() == H5T_FLOAT;
  switch (in->ConsumeIntegralInRange(0, 2)) {
    case 0:  // gone
      set.close();
      f.unlink(name);
      return;
    case 1: {  // a new shape of fuzzed doubles
      set.close();
      f.unlink(name);
      const int new_rank = in->ConsumeIntegralInRange(0, 3);
      std::vector<hsize_t> new_dims(new_rank);
      hsize_t n = 1;
      for (hsize_t& d : new_dims) {
        d = in->ConsumeIntegralInRange<hsize_t>(0, 12);
        n *= d;
      }
      std::vector<double> values(n);
      for (double& v : values) v = FuzzedValue(in);
      H5::DataSpace new_space(new_rank, new_dims.data());
      H5::DataSet made =
          f.createDataSet(name, H5::PredType::NATIVE_DOUBLE, new_space);
      if (n > 0) made.write(values.data(), H5::PredType::NATIVE_DOUBLE);
      return;
    }
    default: {  // same shape, a few values replaced
      if (!numeric || count == 0) return;
      std::vector<double> values(count);
      set.read(values.data(), H5::PredType::NATIVE_DOUBLE);
      const int changes = in->ConsumeIntegralInRange(1, 8);
      for (int c = 0; c < changes; ++c)
        values[in->ConsumeIntegralInRange<hsize_t>(0, count - 1)] =
            FuzzedValue(in);
      set.write(values.data(), H5::PredType::NATIVE_DOUBLE);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  H5::Exception::dontPrint();
  for (int i = 0; i < 5; ++i) {
    const fs::path path = DataDir() / kFiles[i];
    if (!fs::exists(path)) {
      std::fprintf(stderr,
                   "fuzz_sofast: %s missing; set MESOSCAN_SOFAST_DATA\n",
                   path.c_str());
      std::exit(77);  // the skip code of its ctest and of scripts/fuzz.sh
    }
    std::vector<std::string> names;
    H5::H5File f(path.string(), H5F_ACC_RDONLY);
    ListDatasets(f.openGroup("/"), "", &names);
    for (const std::string& n : names) Datasets().push_back({i, n});
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mesoscan;
  FuzzedDataProvider in(data, size);
  const fs::path dir = fuzz::ScratchDir();
  SofastFiles files;
  fs::path* paths[] = {&files.measurement, &files.camera, &files.display,
                       &files.orientation, &files.calibration};
  for (int i = 0; i < 5; ++i) {
    *paths[i] = dir / kFiles[i];
    fs::copy_file(DataDir() / kFiles[i], *paths[i],
                  fs::copy_options::overwrite_existing);
  }
  const int mutations = in.ConsumeIntegralInRange(0, 3);
  for (int m = 0; m < mutations; ++m) {
    const Dataset& d = Datasets()[in.ConsumeIntegralInRange<std::size_t>(
        0, Datasets().size() - 1)];
    try {
      Mutate(*paths[d.file], d.name, &in);
    } catch (const H5::Exception&) {
      // A dataset deleted by an earlier mutation of this input.
    }
  }
  if (in.ConsumeBool()) {
    files.facet = dir / "facet.json";
    const std::string facet = in.ConsumeRemainingBytesAsString();
    fuzz::WriteInput("facet.json", facet);
  }
  SofastImportOptions options;
  fuzz::ExpectOnlyInputErrors([&] { ImportSofast(files, options); });
  return 0;
}
