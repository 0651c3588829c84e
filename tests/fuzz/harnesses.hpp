#pragma once
// Fuzz harnesses: each feeds one input to one of the parsers that read what a user or a
// network gives us. Our own errors (LoadError, InputError) are the expected answer to bad
// input; anything else — another exception, a crash, a sanitizer report, a hang — is a
// finding. The same functions run under libFuzzer (fuzz_main.cpp, scripts/fuzz.sh) and, over
// the committed corpora and regressions, in CTest (corpus_replay_test.cpp).

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace contactfusion::fuzz {

struct Harness {
  const char* name;  ///< the target's name: fuzz_<name>, tests/fuzz/corpus/<name>/
  int (*run)(const std::uint8_t* data, std::size_t size);
};

/// Every harness, text inputs first, then the server's DDS message decoders.
const std::vector<Harness>& AllHarnesses();
const Harness* FindHarness(std::string_view name);

// Defined in message_harnesses.cpp (they need a DDS participant for the types).
int ServerMessages(const std::uint8_t* data, std::size_t size);
/// Writes one seed per input type of the server (a real sample's wire bytes) into `dir`.
void WriteServerMessageSeeds(const std::string& dir);

}  // namespace contactfusion::fuzz
