// Owning single-channel planes and the non-owning views that kernels take.
#pragma once

#include <algorithm>
#include <cstddef>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include "mesoscan/util/check.h"
#include "mesoscan/util/parallel.h"

namespace mesoscan {

// Non-owning, row-major view of width x height elements (stride in elements).
template <typename T>
struct PlaneView {
  PlaneView() = default;
  PlaneView(T* d, int w, int h, std::ptrdiff_t s)
      : data(d), width(w), height(h), stride(s) {}
  // A view of T converts to a view of const T.
  template <typename U, typename = std::enable_if_t<std::is_same_v<const U, T>>>
  PlaneView(const PlaneView<U>& o)  // NOLINT(runtime/explicit)
      : data(o.data), width(o.width), height(o.height), stride(o.stride) {}

  T* data = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride = 0;

  T* Row(int y) const { return data + y * stride; }
  T& operator()(int x, int y) const { return data[y * stride + x]; }
  bool empty() const { return data == nullptr || width == 0 || height == 0; }
};

// Large buffers: page-aligned anonymous mappings. A freed one keeps its
// pages (up to 2 GiB or a quarter of the memory in all) for the next large
// allocation, which takes them whole, in part, or gathered from several
// with mremap: on virtual machines a fresh page's first touch costs more
// than the work done on it (docs/benchmarks.md); pages moved by mremap are
// faulted in again there, at about half a fresh page's cost. Contents of a reused buffer are left as they were.
// Transparent huge pages are not requested: the kernel then spends the time
// clearing them. Sanitizer builds use aligned_alloc, so that a use after
// free is seen.
void* AllocateLarge(std::size_t bytes);
void FreeLarge(void* p, std::size_t bytes);
// Bytes kept for reuse now, and their release to the system.
std::size_t RetainedLargeBytes();
void ReleaseRetainedLarge();
constexpr std::size_t kLargeAllocation = std::size_t{4} << 20;

// Allocator that leaves elements default-initialised (no zero fill): large
// outputs are written once by their kernel, and a fill would only add a pass.
template <typename T>
struct DefaultInitAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  using std::allocator<T>::allocator;
  T* allocate(std::size_t n) {
    if (n * sizeof(T) >= kLargeAllocation)
      return static_cast<T*>(AllocateLarge(n * sizeof(T)));
    return std::allocator<T>::allocate(n);
  }
  void deallocate(T* p, std::size_t n) {
    if (n * sizeof(T) >= kLargeAllocation) {
      FreeLarge(p, n * sizeof(T));
      return;
    }
    std::allocator<T>::deallocate(p, n);
  }
  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

// Calls fn(b, e) over [0, n) elements of T: from all threads (chunks of at
// least 1 MiB) when the range is a large allocation, else at once.
template <typename T, typename Fn>
void ForLargeRange(std::size_t n, const Fn& fn) {
  if (n * sizeof(T) < kLargeAllocation) {
    fn(std::size_t{0}, n);
    return;
  }
  const long grain = static_cast<long>((std::size_t{1} << 20) / sizeof(T));
  ParallelFor(
      0, static_cast<long>(n),
      [&fn](long b, long e) {
        fn(static_cast<std::size_t>(b), static_cast<std::size_t>(e));
      },
      grain);
}

// Owning, contiguous plane. Copies are explicit (Clone) to keep large images
// from being duplicated by accident.
template <typename T>
class Plane {
 public:
  Plane() = default;
  // Uninitialised for trivial T: the caller writes every element.
  Plane(int width, int height)
      : width_(width),
        height_(height),
        data_(static_cast<std::size_t>(width) * height) {
    MESO_CHECK(width >= 0 && height >= 0);
  }
  // Large planes are filled (their pages first touched) by all threads.
  Plane(int width, int height, T fill)
      : width_(width),
        height_(height),
        data_(static_cast<std::size_t>(width) * height) {
    MESO_CHECK(width >= 0 && height >= 0);
    T* d = data_.data();
    ForLargeRange<T>(data_.size(), [d, &fill](std::size_t b, std::size_t e) {
      std::fill(d + b, d + e, fill);
    });
  }
  Plane(Plane&&) noexcept = default;
  Plane& operator=(Plane&&) noexcept = default;
  Plane(const Plane&) = delete;
  Plane& operator=(const Plane&) = delete;

  Plane Clone() const {
    Plane copy(width_, height_);
    const T* from = data_.data();
    T* to = copy.data_.data();
    ForLargeRange<T>(data_.size(), [from, to](std::size_t b, std::size_t e) {
      std::copy(from + b, from + e, to + b);
    });
    return copy;
  }

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t size() const { return data_.size(); }
  bool empty() const { return data_.empty(); }
  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  T& operator()(int x, int y) {
    return data_[static_cast<std::size_t>(y) * width_ + x];
  }
  const T& operator()(int x, int y) const {
    return data_[static_cast<std::size_t>(y) * width_ + x];
  }
  T* Row(int y) { return data_.data() + static_cast<std::size_t>(y) * width_; }
  const T* Row(int y) const {
    return data_.data() + static_cast<std::size_t>(y) * width_;
  }

  PlaneView<T> View() { return {data_.data(), width_, height_, width_}; }
  PlaneView<const T> View() const {
    return {data_.data(), width_, height_, width_};
  }

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<T, DefaultInitAllocator<T>> data_;
};

// Read-only views of a set of planes (e.g. a capture's images), for kernels.
template <typename T>
std::vector<PlaneView<const T>> ViewsOf(const std::vector<Plane<T>>& planes) {
  std::vector<PlaneView<const T>> views;
  views.reserve(planes.size());
  for (const Plane<T>& p : planes) views.push_back(p.View());
  return views;
}

// Every `step`-th pixel of each axis, from (0, 0): a quick preview of a large
// plane (no filtering).
template <typename T>
Plane<T> Subsample(const Plane<T>& p, int step) {
  const int w = (p.width() + step - 1) / step,
            h = (p.height() + step - 1) / step;
  Plane<T> out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out(x, y) = p(x * step, y * step);
  return out;
}

}  // namespace mesoscan
