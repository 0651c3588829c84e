#pragma once
/// @file
/// Strongly typed identifiers in the style of Drake's Identifier<Tag>.

#include <cstdint>
#include <functional>

namespace contactfusion {

/// An id distinct from every other id type. The default-constructed value is invalid; valid
/// values are handed out by the owner (e.g. the integrator for sources) and never reused.
template <class Tag>
class Identifier {
 public:
  constexpr Identifier() = default;
  constexpr explicit Identifier(std::uint32_t value) : value_(value) {}

  constexpr std::uint32_t value() const { return value_; }
  constexpr bool is_valid() const { return value_ != 0; }

  friend constexpr bool operator==(Identifier a, Identifier b) { return a.value_ == b.value_; }
  friend constexpr bool operator!=(Identifier a, Identifier b) { return a.value_ != b.value_; }
  friend constexpr bool operator<(Identifier a, Identifier b) { return a.value_ < b.value_; }

 private:
  std::uint32_t value_ = 0;
};

/// A dense index into one kind of array (a model's links, a scene's objects), distinct from
/// every other index type so a link index cannot address objects. "None" is an empty
/// std::optional, never −1.
template <class Tag>
class TypeSafeIndex {
 public:
  /// @pre value >= 0.
  constexpr explicit TypeSafeIndex(int value) : value_(value) {}
  constexpr int value() const { return value_; }
  friend constexpr bool operator==(TypeSafeIndex a, TypeSafeIndex b) { return a.value_ == b.value_; }
  friend constexpr bool operator!=(TypeSafeIndex a, TypeSafeIndex b) { return a.value_ != b.value_; }
  friend constexpr bool operator<(TypeSafeIndex a, TypeSafeIndex b) { return a.value_ < b.value_; }

 private:
  int value_;
};

}  // namespace contactfusion

template <class Tag>
struct std::hash<contactfusion::Identifier<Tag>> {
  std::size_t operator()(contactfusion::Identifier<Tag> id) const noexcept {
    return std::hash<std::uint32_t>()(id.value());
  }
};
