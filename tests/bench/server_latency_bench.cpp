// The server under its real load, end to end: `contactfusion serve` as its own process and the
// simulated robot (simrobot's publishing, in this process) at 1 kHz in real time for 60 s —
// joint states and wrench at 1 kHz, tactile 100 Hz, depth 30 Hz, object poses 10 Hz. Per
// wrench: from its publish to its cycle's contacts received (p50 / p99 / max) and the cycles
// that never came. Baselines in the same run: ddsperf's round trip (1 kB at 1 kHz) on the same
// loopback, and the service cycle of contactfusion_service_bench beside the server's own.
// Not a CTest case (it takes about 90 s and measures the machine).
// Run: ./build/tests/bench/contactfusion_server_latency_bench [seconds]
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "contactfusion/cli/simrobot_command.hpp"

namespace {

// Starts `args` with stdout and stderr into `log`; @return its pid.
pid_t Spawn(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    FILE* f = std::fopen(log.c_str(), "w");
    if (f) {
      dup2(fileno(f), 1);
      dup2(fileno(f), 2);
    }
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    std::_Exit(127);
  }
  return pid;
}

int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 60.0;
  const std::string dir = CONTACTFUSION_SOURCE_DIR;
  setenv("CYCLONEDDS_URI", ("file://" + dir + "/config/cyclonedds_loopback.xml").c_str(), 0);
  const std::string tmp = "/tmp/contactfusion_latency_bench";
  std::system(("mkdir -p " + tmp).c_str());

  // 1. ddsperf round trip, 1 kB at 1 kHz, 10 s: the median over its per-second lines.
  const pid_t pong = Spawn({"ddsperf", "-i", "21", "-D", "13", "pong"}, tmp + "/pong.log");
  usleep(500000);
  const pid_t ping = Spawn({"ddsperf", "-i", "21", "-D", "11", "ping", "1kHz", "size", "1k"}, tmp + "/ping.log");
  Wait(ping);
  kill(pong, SIGINT);
  Wait(pong);
  std::vector<double> rtt50, rtt99;
  const std::regex line(R"(size 1024 mean [0-9.]+us min [0-9.]+us 50% ([0-9.]+)us 90% [0-9.]+us 99% ([0-9.]+)us)");
  const std::string ping_log = Read(tmp + "/ping.log");
  for (std::sregex_iterator it(ping_log.begin(), ping_log.end(), line), end; it != end; ++it) {
    rtt50.push_back(std::stod((*it)[1]));
    rtt99.push_back(std::stod((*it)[2]));
  }
  if (rtt50.empty()) std::cerr << "no ddsperf figures (is cyclonedds-tools installed?): " << tmp << "/ping.log\n";

  // 2. The server and the robot.
  const pid_t serve = Spawn({CONTACTFUSION_BINARY, "serve", "--namespace", "/bench", "--domain", "22"}, tmp + "/serve.log");
  contactfusion::predictor::SimRobotOptions o;
  o.scenario = dir + "/config/scenarios/builtin.yaml";
  o.ns = "/bench";
  o.domain = 22;
  o.touches = static_cast<int>(seconds / 3) + 2;  // a touch publishes about 3-4 s
  o.duration_s = seconds;
  o.latency = true;
  std::vector<double> latency;
  std::uint64_t lost = 0;
  o.latencies_us = &latency;
  o.lost = &lost;
  std::ostringstream robot_out, robot_err;
  const int rc = contactfusion::predictor::RunSimRobot(o, robot_out, robot_err);
  kill(serve, SIGINT);
  Wait(serve);
  if (rc != 0) {
    std::cerr << robot_err.str() << "simrobot exited " << rc << '\n';
    return 1;
  }
  const std::string serve_log = Read(tmp + "/serve.log");
  std::smatch m;
  double cycle50 = 0, cycle99 = 0;
  if (std::regex_search(serve_log, m, std::regex(R"(cycle time p50 ([0-9.]+) us, p99 ([0-9.]+) us)"))) {
    cycle50 = std::stod(m[1]);
    cycle99 = std::stod(m[2]);
  }

  // 3. The service bench, alone, in the same run.
  double bench50 = 0, bench99 = 0;
  const pid_t bench = Spawn({std::string(CONTACTFUSION_BENCH_DIR) + "/contactfusion_service_bench"}, tmp + "/service_bench.log");
  Wait(bench);
  const std::string bench_log = Read(tmp + "/service_bench.log");
  if (std::regex_search(bench_log, m, std::regex(R"(shipped[^\n]*median ([0-9.]+) us, p99 ([0-9.]+) us)"))) {
    bench50 = std::stod(m[1]);
    bench99 = std::stod(m[2]);
  }

  {  // every wrench's latency, in order, for a closer look
    std::ofstream f(tmp + "/latencies_us.txt");
    for (double v : latency) f << v << '\n';
  }
  const double lat50 = Percentile(latency, 0.5), lat99 = Percentile(latency, 0.99);
  const double lat_max = latency.empty() ? 0 : *std::max_element(latency.begin(), latency.end());
  std::printf("server latency, %.0f s at 1 kHz (%zu cycles): wrench published -> its contacts received\n", seconds, latency.size());
  std::printf("  p50 %8.0f us   p99 %8.0f us   max %8.0f us   cycles never received: %llu\n", lat50, lat99, lat_max,
              static_cast<unsigned long long>(lost));
  std::printf("ddsperf round trip (1 kB, 1 kHz, same loopback, this run): p50 %.0f us, p99 %.0f us\n", Median(rtt50), Median(rtt99));
  std::printf("  latency / ddsperf round trip: p50 %.1f, p99 %.1f\n", Median(rtt50) > 0 ? lat50 / Median(rtt50) : 0,
              Median(rtt99) > 0 ? lat99 / Median(rtt99) : 0);
  std::printf("service cycle inside the server (the wrench's delivery): p50 %.0f us, p99 %.0f us\n", cycle50, cycle99);
  std::printf("service cycle in contactfusion_service_bench (alone, this run): p50 %.0f us, p99 %.0f us\n", bench50, bench99);
  std::printf("  server / bench: p50 %.2f, p99 %.2f\n", bench50 > 0 ? cycle50 / bench50 : 0, bench99 > 0 ? cycle99 / bench99 : 0);
  std::printf("server's own account: %s", serve_log.substr(serve_log.find("contactfusion serve: wrench") == std::string::npos ? serve_log.size() : serve_log.find("contactfusion serve: wrench")).c_str());
  return 0;
}
