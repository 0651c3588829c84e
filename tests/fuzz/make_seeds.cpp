// Writes the server_messages seeds (tests/fuzz/corpus/server_messages): real samples' wire
// bytes, which a hand-written file would get wrong. Run once when a message type changes.
#include <cstdio>

#include "fuzz/harnesses.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  contactfusion::fuzz::WriteServerMessageSeeds(argv[1]);
  return 0;
}
