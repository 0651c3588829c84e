#include "contactfusion/fusion/internal/flat_key_map.hpp"

#include <gtest/gtest.h>

#include <random>
#include <unordered_map>

namespace contactfusion::fusion::internal {
namespace {

// Random inserts and erases against std::unordered_map: exercises probing, growth and
// backward-shift deletion across wrap-around.
TEST(FlatKeyMapTest, AgreesWithUnorderedMap) {
  std::mt19937_64 rng(42);
  FlatKeyMap map(16);
  std::unordered_map<std::uint64_t, std::uint32_t> reference;
  std::uniform_int_distribution<std::uint64_t> key_dist(0, 3000);  // dense: many collisions
  for (int step = 0; step < 200000; ++step) {
    const std::uint64_t key = key_dist(rng) * 0x10001ull;
    if (rng() % 3 == 0) {
      EXPECT_EQ(map.Erase(key), reference.erase(key) == 1);
    } else {
      const auto value = static_cast<std::uint32_t>(step);
      auto [stored, inserted] = map.Insert(key, value);
      auto [it, ref_inserted] = reference.emplace(key, value);
      EXPECT_EQ(inserted, ref_inserted);
      EXPECT_EQ(*stored, it->second);
    }
    ASSERT_EQ(map.size(), reference.size());
  }
  for (const auto& [k, v] : reference) {
    const std::uint32_t* found = map.Find(k);
    ASSERT_NE(found, nullptr);
    EXPECT_EQ(*found, v);
  }
  std::size_t visited = 0;
  map.ForEach([&](std::uint64_t k, std::uint32_t v) {
    ++visited;
    EXPECT_EQ(reference.at(k), v);
  });
  EXPECT_EQ(visited, reference.size());
  map.Clear();
  EXPECT_EQ(map.size(), 0u);
  EXPECT_EQ(map.Find(3 * 0x10001ull), nullptr);
}

}  // namespace
}  // namespace contactfusion::fusion::internal
