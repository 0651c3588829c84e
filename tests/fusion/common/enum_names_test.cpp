#include "contactfusion/common/enum_names.hpp"

#include <gtest/gtest.h>

#include <array>

namespace contactfusion {
namespace test_enums {

enum class Colour { kRed, kGreen, kBlue };
constexpr std::array<EnumName<Colour>, 3> EnumNames(Colour*) {
  return {{{Colour::kRed, "red"}, {Colour::kGreen, "green"}, {Colour::kBlue, "blue"}}};
}

}  // namespace test_enums
namespace {

using test_enums::Colour;

TEST(EnumNamesTest, ParsesAndNamesThroughTheTableBesideTheEnum) {
  EXPECT_EQ(ParseEnumName<Colour>("green"), Colour::kGreen);
  EXPECT_EQ(ParseEnumName<Colour>("Green"), std::nullopt);  // names are exact
  EXPECT_EQ(ParseEnumName<Colour>(""), std::nullopt);
  EXPECT_EQ(NameOfEnum(Colour::kBlue), "blue");
  EXPECT_EQ(NameOfEnum(static_cast<Colour>(7)), "?");
  static_assert(*ParseEnumName<Colour>("red") == Colour::kRed, "usable at compile time");
}

TEST(EnumNamesTest, ChoicesListEveryNameForMessages) {
  EXPECT_EQ(EnumChoices<Colour>(), "\"red\", \"green\" or \"blue\"");
}

}  // namespace
}  // namespace contactfusion
