#pragma once
/// @file
/// Open-addressing hash map from a packed 48-bit voxel key to a 32-bit index: linear probing,
/// backward-shift deletion (no tombstones), power-of-two capacity kept ≤ 50 % full. It is the
/// live store's index; a node-based map costs an allocation per voxel and a pointer chase.

#include <cstdint>
#include <vector>

namespace contactfusion::fusion::internal {

class FlatKeyMap {
 public:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // never a packed 48-bit key

  explicit FlatKeyMap(std::size_t initial_capacity = 64) { Rehash(RoundUp(initial_capacity)); }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

  /// The value for `key`, or nullptr.
  const std::uint32_t* Find(std::uint64_t key) const {
    std::size_t i = Slot(key);
    while (true) {
      const Cell& c = cells_[i];
      if (c.key == key) return &c.value;
      if (c.key == kEmpty) return nullptr;
      i = (i + 1) & mask_;
    }
  }
  std::uint32_t* Find(std::uint64_t key) {
    return const_cast<std::uint32_t*>(static_cast<const FlatKeyMap*>(this)->Find(key));
  }

  /// Inserts `key` with `value` unless present. Returns the stored value's address and
  /// whether it was inserted. Addresses are invalidated by the next insertion or erase.
  std::pair<std::uint32_t*, bool> Insert(std::uint64_t key, std::uint32_t value) {
    if ((size_ + 1) * 2 > cells_.size()) Rehash(cells_.size() * 2);
    std::size_t i = Slot(key);
    while (true) {
      Cell& c = cells_[i];
      if (c.key == key) return {&c.value, false};
      if (c.key == kEmpty) {
        c.key = key;
        c.value = value;
        ++size_;
        return {&c.value, true};
      }
      i = (i + 1) & mask_;
    }
  }

  /// Removes `key`; returns whether it was present.
  bool Erase(std::uint64_t key) {
    std::size_t i = Slot(key);
    while (true) {
      if (cells_[i].key == kEmpty) return false;
      if (cells_[i].key == key) break;
      i = (i + 1) & mask_;
    }
    // Backward-shift: pull later cells of the probe run into the hole where allowed.
    std::size_t hole = i;
    std::size_t j = i;
    while (true) {
      j = (j + 1) & mask_;
      if (cells_[j].key == kEmpty) break;
      const std::size_t home = Slot(cells_[j].key);
      // Move j into the hole iff its home is not cyclically within (hole, j].
      const bool home_in_range = hole <= j ? (hole < home && home <= j) : (hole < home || home <= j);
      if (!home_in_range) {
        cells_[hole] = cells_[j];
        hole = j;
      }
    }
    cells_[hole].key = kEmpty;
    --size_;
    return true;
  }

  /// Removes every element and keeps the capacity (no allocation on reuse).
  void Clear() {
    if (size_ == 0) return;
    for (Cell& c : cells_) c.key = kEmpty;
    size_ = 0;
  }

  /// Calls f(key, value) for every element, in slot order (not sorted).
  template <class F>
  void ForEach(F&& f) const {
    for (const Cell& c : cells_)
      if (c.key != kEmpty) f(c.key, c.value);
  }

 private:
  struct Cell {
    std::uint64_t key = kEmpty;
    std::uint32_t value = 0;
  };

  static std::size_t RoundUp(std::size_t n) {
    std::size_t c = 16;
    while (c < n) c *= 2;
    return c;
  }
  std::size_t Slot(std::uint64_t key) const {
    // Fibonacci hashing: the high bits of the product mix all key bits.
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_);
  }
  void Rehash(std::size_t capacity) {
    std::vector<Cell> old;
    old.swap(cells_);
    cells_.assign(capacity, Cell{});
    mask_ = capacity - 1;
    shift_ = 64;
    for (std::size_t c = capacity; c > 1; c >>= 1) --shift_;
    size_ = 0;
    for (const Cell& c : old)
      if (c.key != kEmpty) Insert(c.key, c.value);
  }

  std::vector<Cell> cells_;
  std::size_t mask_ = 0;
  unsigned shift_ = 64;
  std::size_t size_ = 0;
};

}  // namespace contactfusion::fusion::internal
