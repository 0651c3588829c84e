#include "contactfusion/cli/serve_command.hpp"

#include <atomic>
#include <csignal>
#include <iomanip>
#include <ostream>

#include "contactfusion/cli/data_dir.hpp"
#include "contactfusion/common/error.hpp"
#include "contactfusion/dds/entity.hpp"

namespace contactfusion::predictor {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop = true; }

}  // namespace

int RunServe(server::ServerOptions options, std::ostream& out, std::ostream& err) {
  if (options.config.empty()) options.config = DataFile("config/service.yaml");
  if (!(options.markers_rate >= 0) || !(options.diagnostics_rate > 0)) {
    err << "contactfusion serve: --markers-rate must be >= 0 (0: none)\n";
    return 2;
  }
  std::unique_ptr<server::PredictionServer> server;
  try {
    server = std::make_unique<server::PredictionServer>(options, &err);
  } catch (const LoadError& e) {
    err << "contactfusion serve: " << e.what() << '\n';
    return 2;
  } catch (const std::invalid_argument& e) {
    err << "contactfusion serve: " << e.what() << '\n';
    return 2;
  } catch (const std::runtime_error& e) {  // DDS, the recording
    err << "contactfusion serve: " << e.what() << '\n';
    return 2;
  }
  out << "contactfusion serve: serving " << options.config << "\n";
  for (const auto& t : server->topics())
    out << "  " << std::left << std::setw(8) << t.role << std::setw(36) << t.name << std::setw(44) << t.type << t.qos << '\n';
  out << "contactfusion serve: Ctrl-C stops" << std::endl;
  g_stop = false;
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const int rc = server->Run(g_stop);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  return rc;
}

}  // namespace contactfusion::predictor
