#include "mesoscan/util/image.h"

#include <cstdlib>
#include <new>

namespace mesoscan {

void* AllocateLarge(std::size_t bytes) {
  constexpr std::size_t kPage = 4096;
  const std::size_t rounded = (bytes + kPage - 1) / kPage * kPage;
  void* p = std::aligned_alloc(kPage, rounded);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

void FreeLarge(void* p, std::size_t) { std::free(p); }

}  // namespace mesoscan
