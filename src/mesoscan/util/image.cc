#include "mesoscan/util/image.h"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <new>
#include <unordered_map>
#include <vector>

#include "mesoscan/util/sanitizer.h"

namespace mesoscan {
namespace {

constexpr std::size_t kPage = 4096;
std::size_t RoundUp(std::size_t bytes) {
  return (bytes + kPage - 1) / kPage * kPage;
}

#ifndef MESOSCAN_LSAN

// A page range inside one mapping (so that mremap can move it whole).
struct Piece {
  char* p;
  std::size_t bytes;
};

// Remainders smaller than this are unmapped rather than kept: assembling a
// buffer from many would cost mappings (each piece is one).
constexpr std::size_t kMinPiece = std::size_t{1} << 20;

std::size_t MaxRetained() {
  static const std::size_t max = [] {
    const long pages = sysconf(_SC_PHYS_PAGES);
    const std::size_t quarter =
        pages > 0 ? static_cast<std::size_t>(pages) * kPage / 4 : 0;
    return std::min(std::size_t{2} << 30, quarter);
  }();
  return max;
}

class PageCache {
 public:
  void* Allocate(std::size_t bytes) {
    const std::size_t need = RoundUp(bytes);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (void* p = TakeWhole(need)) return p;
      if (retained_ >= need) return Assemble(need);
    }
    void* p = mmap(nullptr, need, PROT_READ | PROT_WRITE,
                   MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    return p;
  }

  void Free(void* p, std::size_t bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = assembled_.find(p);
    if (it == assembled_.end()) {
      Keep({static_cast<char*>(p), RoundUp(bytes)});
    } else {
      for (const Piece& piece : it->second) Keep(piece);
      assembled_.erase(it);
    }
    while (retained_ > MaxRetained()) {  // the oldest go first
      munmap(pieces_.front().p, pieces_.front().bytes);
      retained_ -= pieces_.front().bytes;
      pieces_.erase(pieces_.begin());
    }
  }

  std::size_t Retained() {
    std::lock_guard<std::mutex> lock(mutex_);
    return retained_;
  }

  void Release() {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const Piece& piece : pieces_) munmap(piece.p, piece.bytes);
    pieces_.clear();
    retained_ = 0;
  }

 private:
  void Keep(const Piece& piece) {
    if (piece.bytes < kMinPiece) {
      munmap(piece.p, piece.bytes);
      return;
    }
    pieces_.push_back(piece);
    retained_ += piece.bytes;
  }

  // The front `need` bytes of a piece, the rest kept.
  char* Split(std::size_t index, std::size_t need) {
    const Piece piece = pieces_[index];
    pieces_.erase(pieces_.begin() + static_cast<long>(index));
    retained_ -= piece.bytes;
    if (piece.bytes > need) Keep({piece.p + need, piece.bytes - need});
    return piece.p;
  }

  // The smallest retained piece of at least `need` bytes, or null.
  void* TakeWhole(std::size_t need) {
    std::size_t best = pieces_.size();
    for (std::size_t i = 0; i < pieces_.size(); ++i)
      if (pieces_[i].bytes >= need &&
          (best == pieces_.size() || pieces_[i].bytes < pieces_[best].bytes))
        best = i;
    return best == pieces_.size() ? nullptr : Split(best, need);
  }

  // `need` bytes (retained_ >= need) from the largest pieces, moved next to
  // each other into one reserved range; a piece that will not move is
  // replaced by fresh pages there.
  void* Assemble(std::size_t need) {
    void* reserved = mmap(nullptr, need, PROT_NONE,
                          MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (reserved == MAP_FAILED) throw std::bad_alloc();
    char* base = static_cast<char*>(reserved);
    std::vector<Piece> parts;
    std::size_t offset = 0;
    while (offset < need) {
      if (pieces_.empty()) {  // small remainders were dropped on the way
        if (mmap(base + offset, need - offset, PROT_READ | PROT_WRITE,
                 MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED, -1,
                 0) == MAP_FAILED) {
          munmap(base, need);
          throw std::bad_alloc();
        }
        parts.push_back({base + offset, need - offset});
        break;
      }
      std::size_t largest = 0;
      for (std::size_t i = 1; i < pieces_.size(); ++i)
        if (pieces_[i].bytes > pieces_[largest].bytes) largest = i;
      const std::size_t len = std::min(pieces_[largest].bytes, need - offset);
      char* from = Split(largest, len);
      if (mremap(from, len, len, MREMAP_MAYMOVE | MREMAP_FIXED,
                 base + offset) == MAP_FAILED) {
        munmap(from, len);
        if (mmap(base + offset, len, PROT_READ | PROT_WRITE,
                 MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED, -1,
                 0) == MAP_FAILED) {
          munmap(base, need);  // with the parts moved there
          throw std::bad_alloc();
        }
      }
      parts.push_back({base + offset, len});
      offset += len;
    }
    assembled_[base] = std::move(parts);
    return base;
  }

  std::mutex mutex_;
  std::vector<Piece> pieces_;  // oldest first
  std::size_t retained_ = 0;
  std::unordered_map<void*, std::vector<Piece>> assembled_;
};

PageCache& Cache() {
  static PageCache* cache = new PageCache;  // never destroyed: planes of
  return *cache;                            // static objects free late
}

#endif  // MESOSCAN_LSAN

}  // namespace

#ifndef MESOSCAN_LSAN

void* AllocateLarge(std::size_t bytes) { return Cache().Allocate(bytes); }
void FreeLarge(void* p, std::size_t bytes) { Cache().Free(p, bytes); }
std::size_t RetainedLargeBytes() { return Cache().Retained(); }
void ReleaseRetainedLarge() { Cache().Release(); }

#else  // sanitizers see every large buffer's use after free

void* AllocateLarge(std::size_t bytes) {
  void* p = std::aligned_alloc(kPage, RoundUp(bytes));
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void FreeLarge(void* p, std::size_t) { std::free(p); }
std::size_t RetainedLargeBytes() { return 0; }
void ReleaseRetainedLarge() {}

#endif

}  // namespace mesoscan
