#pragma once
/// @file
/// Resizing a vector of objects that own buffers (contacts with their voxel lists) without
/// losing those buffers: a 1 kHz cycle whose contact count goes 3 → 2 → 3 must not free a
/// contact's storage and allocate it again.

#include <cstddef>
#include <utility>
#include <vector>

namespace contactfusion::common {

/// Resizes `v` to `n`: surplus elements are moved into `spare` instead of destroyed, and
/// growth takes elements back from `spare` before constructing new ones. The elements' values
/// are unspecified after a resize (the caller overwrites them); their storage is kept.
template <class T>
void ResizeKeepingStorage(std::vector<T>* v, std::size_t n, std::vector<T>* spare) {
  while (v->size() > n) {
    spare->push_back(std::move(v->back()));
    v->pop_back();
  }
  while (v->size() < n && !spare->empty()) {
    v->push_back(std::move(spare->back()));
    spare->pop_back();
  }
  v->resize(n);
}

}  // namespace contactfusion::common
