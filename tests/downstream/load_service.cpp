// Loads the installed service configuration (argv[1]) and runs one cycle's worth of input.
#include <cstdio>

#include "contactfusion/io/service_config_yaml.hpp"

using namespace contactfusion;

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  predictor::PredictionService service(predictor::LoadServiceSetup(argv[1]));
  const auto why = service.OnJointState(Timestamp(1'000'000), {"joint2"}, {0.5});
  std::printf("downstream: service loaded, %zu sources, joint state %s\n", service.Health().size(),
              why ? why->detail.c_str() : "taken");
  return why ? 1 : 0;
}
