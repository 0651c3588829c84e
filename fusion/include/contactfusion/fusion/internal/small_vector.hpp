#pragma once
/// @file
/// A vector of trivially copyable elements that keeps its first N elements inline, so a
/// voxel's entries (usually one per source, a handful) sit next to the voxel instead of in
/// a separate heap block: one cache miss per voxel touched instead of two. Only the part of
/// std::vector's interface the space needs.

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <initializer_list>
#include <memory>
#include <type_traits>

namespace contactfusion::fusion::internal {

template <class T, std::size_t N>
class SmallVector {
  static_assert(std::is_trivially_copyable_v<T>, "SmallVector moves elements with memmove");

 public:
  using value_type = T;
  using iterator = T*;
  using const_iterator = const T*;

  SmallVector() = default;
  SmallVector(std::initializer_list<T> init) { assign(init.begin(), init.end()); }
  SmallVector(const SmallVector& o) { assign(o.begin(), o.end()); }
  SmallVector& operator=(const SmallVector& o) {
    if (this != &o) assign(o.begin(), o.end());
    return *this;
  }
  SmallVector& operator=(std::initializer_list<T> init) {
    assign(init.begin(), init.end());
    return *this;
  }
  ~SmallVector() = default;

  T* data() { return heap_ ? heap_.get() : reinterpret_cast<T*>(inline_); }
  const T* data() const { return heap_ ? heap_.get() : reinterpret_cast<const T*>(inline_); }
  iterator begin() { return data(); }
  iterator end() { return data() + size_; }
  const_iterator begin() const { return data(); }
  const_iterator end() const { return data() + size_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  T& operator[](std::size_t i) { return data()[i]; }
  const T& operator[](std::size_t i) const { return data()[i]; }
  T& back() { return data()[size_ - 1]; }

  /// Keeps the capacity (a reused voxel allocates nothing).
  void clear() { size_ = 0; }

  void push_back(const T& v) { *insert(end(), v) = v; }

  /// Inserts `v` before `pos`; returns its position.
  iterator insert(iterator pos, const T& v) {
    const std::size_t at = static_cast<std::size_t>(pos - begin());
    const T copy = v;  // `v` may live inside this vector
    Reserve(size_ + 1);
    T* d = data();
    std::memmove(static_cast<void*>(d + at + 1), d + at, (size_ - at) * sizeof(T));
    d[at] = copy;
    ++size_;
    return d + at;
  }

  iterator erase(iterator pos) { return erase(pos, pos + 1); }
  iterator erase(iterator first, iterator last) {
    const std::size_t from = static_cast<std::size_t>(first - begin());
    const std::size_t count = static_cast<std::size_t>(last - first);
    T* d = data();
    std::memmove(static_cast<void*>(d + from), d + from + count, (size_ - from - count) * sizeof(T));
    size_ -= count;
    return d + from;
  }

 private:
  template <class It>
  void assign(It first, It last) {
    size_ = 0;
    Reserve(static_cast<std::size_t>(last - first));
    std::copy(first, last, data());
    size_ = static_cast<std::size_t>(last - first);
  }
  void Reserve(std::size_t n) {
    if (n <= capacity_) return;
    const std::size_t capacity = std::max(n, capacity_ * 2);
    std::unique_ptr<T[]> grown(new T[capacity]);
    std::memcpy(static_cast<void*>(grown.get()), data(), size_ * sizeof(T));
    heap_ = std::move(grown);
    capacity_ = capacity;
  }

  alignas(T) unsigned char inline_[N * sizeof(T)];
  std::unique_ptr<T[]> heap_;
  std::size_t size_ = 0;
  std::size_t capacity_ = N;
};

}  // namespace contactfusion::fusion::internal
