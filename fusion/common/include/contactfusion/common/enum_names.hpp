#pragma once
/// @file
/// Names of enums in configs and records, declared beside each enum. An enum that a file
/// may name provides, in its own namespace (found by argument-dependent lookup),
///
///     constexpr std::array<EnumName<E>, N> EnumNames(E*) { return {{{E::kA, "a"}, ...}}; }
///
/// and the YAML archive, the record codecs and the messages use only these helpers, so no
/// reader has to know the enums of the modules it reads.

#include <optional>
#include <string>
#include <string_view>

namespace contactfusion {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

/// The enum value named `name`, or std::nullopt.
template <class E>
constexpr std::optional<E> ParseEnumName(std::string_view name) {
  for (const auto& e : EnumNames(static_cast<E*>(nullptr)))
    if (e.name == name) return e.value;
  return std::nullopt;
}

/// The name of `value` ("?" for a value outside the table).
template <class E>
constexpr std::string_view NameOfEnum(E value) {
  for (const auto& e : EnumNames(static_cast<E*>(nullptr)))
    if (e.value == value) return e.name;
  return "?";
}

/// Every name, for messages: `"a", "b" or "c"`.
template <class E>
std::string EnumChoices() {
  const auto names = EnumNames(static_cast<E*>(nullptr));
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += "\"" + std::string(names[i].name) + "\"";
  }
  return out;
}

}  // namespace contactfusion
