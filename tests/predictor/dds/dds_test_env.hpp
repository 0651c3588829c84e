#pragma once
// DDS in the tests: loopback only (the shipped configuration), each binary on its own domain.
#include <cstdlib>
#include <string>

namespace contactfusion::test {

inline void UseLoopbackDds() {
  const std::string uri = "file://" CONTACTFUSION_SOURCE_DIR "/config/cyclonedds_loopback.xml";
  setenv("CYCLONEDDS_URI", uri.c_str(), 0);
}

}  // namespace contactfusion::test
