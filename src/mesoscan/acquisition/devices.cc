#include "mesoscan/acquisition/devices.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <thread>

#include "mesoscan/illumination/patterns.h"
#include "mesoscan/io/image_io.h"
#include "mesoscan/util/check.h"
#include "mesoscan/util/error.h"

namespace mesoscan {
namespace fs = std::filesystem;

void RecordingDisplay::Show(const std::vector<Plane<uint8_t>>& per_screen) {
  shown_.clear();
  for (const auto& p : per_screen) shown_.push_back(p.Clone());
  ++count_;
  if (also_) also_->Show(per_screen);
}

Plane<uint16_t> GrabMean(Camera16* camera, int photos,
                         const std::string& what) {
  MESO_CHECK(photos >= 1 && photos <= 65536);
  Plane<uint16_t> first = camera->Grab();
  if (photos == 1) return first;
  // 64 photos of 16 bits fit 32 bits: half the memory of doubles at 13.5 MP.
  std::vector<uint32_t> sum(first.data(), first.data() + first.size());
  for (int a = 1; a < photos; ++a) {
    const Plane<uint16_t> more = camera->Grab();
    Require(more.width() == first.width() && more.height() == first.height(),
            what, "the camera changed its image size between photos");
    for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += more.data()[i];
  }
  for (std::size_t i = 0; i < sum.size(); ++i)
    first.data()[i] = static_cast<uint16_t>((sum[i] + photos / 2) / photos);
  return first;
}

SimulatedCamera::SimulatedCamera(const Setup& setup,
                                 std::unique_ptr<Sample> sample,
                                 const RenderOptions& options,
                                 const RecordingDisplay& display,
                                 std::size_t cache_bytes)
    : setup_(setup),
      sample_(std::move(sample)),
      options_(options),
      display_(display),
      renderer_(setup_, *sample_, options_),
      cache_(renderer_.CacheScreenSamples(cache_bytes)) {
  // Exposure from an all-white screen, as a user sets it before a scan.
  exposure_ =
      renderer_.ChooseExposure(Render(UniformScreenImages(setup_, 255)));
}

Plane<float> SimulatedCamera::Render(
    const std::vector<Plane<uint8_t>>& per_screen) const {
  if (cache_) return renderer_.RenderCachedScreenImage(*cache_, per_screen);
  std::vector<std::vector<Plane<uint8_t>>> images(1);
  for (const auto& p : per_screen) images[0].push_back(p.Clone());
  return std::move(renderer_.RenderScreenImages(images)[0]);
}

Plane<uint16_t> SimulatedCamera::Grab() {
  MESO_CHECK(display_.count() > 0);
  return renderer_.Expose(Render(display_.shown()), exposure_ * relative_,
                          frames_++);
}

double SimulatedCamera::SetExposure(double relative) {
  MESO_CHECK(relative > 0);
  relative_ = relative;
  return relative_;
}

std::string SimulatedCamera::Describe() const {
  return "simulated camera " + std::to_string(setup_.camera.width) + "x" +
         std::to_string(setup_.camera.height) + ", exposure " +
         std::to_string(exposure_ * relative_) + ", noise " +
         std::to_string(options_.noise_sigma);
}

FolderCamera::FolderCamera(const fs::path& folder,
                           std::chrono::milliseconds timeout,
                           const std::atomic<bool>* stop, std::FILE* prompt)
    : folder_(folder), timeout_(timeout), stop_(stop), prompt_(prompt) {
  Require(fs::is_directory(folder_), folder_.string(),
          "is not a folder to watch for photos");
  seen_ = Images();
  initial_ = seen_.size();
}

std::vector<fs::path> FolderCamera::Images() const {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(folder_)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".jpg" ||
        ext == ".jpeg")
      out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

Plane<uint16_t> FolderCamera::Grab() {
  const auto deadline = std::chrono::steady_clock::now() + timeout_;
  if (prompt_) {
    std::fprintf(prompt_, "\atake photo %zu now (waiting for it in %s)\n",
                 seen_.size() - initial_ + 1, folder_.string().c_str());
    std::fflush(prompt_);
  }
  while (true) {
    for (const fs::path& p : Images())
      if (std::find(seen_.begin(), seen_.end(), p) == seen_.end()) {
        // A file still being written may not decode yet: retry until the
        // deadline.
        try {
          Plane<uint16_t> image = ReadIntensity(p);
          seen_.push_back(p);
          return image;
        } catch (const InputError&) {
          if (std::chrono::steady_clock::now() > deadline) throw;
        }
      }
    if (stop_ && stop_->load())
      throw InputError(folder_.string() +
                       ": stopped while waiting for a photo");
    if (std::chrono::steady_clock::now() > deadline)
      throw InputError(folder_.string() + ": no new photo within " +
                       std::to_string(timeout_.count() / 1000.0) + " s");
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

std::string FolderCamera::Describe() const {
  return "photos saved into " + folder_.string() + " by the user's camera";
}

}  // namespace mesoscan
