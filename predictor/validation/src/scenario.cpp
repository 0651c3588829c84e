#include "contactfusion/validation/scenario.hpp"

#include <cmath>
#include <filesystem>

#include "contactfusion/common/error.hpp"
#include "contactfusion/common/yaml_file.hpp"

namespace contactfusion::predictor {

std::vector<RowConfig> ContractRows() {
  const std::vector<std::string> all{"tactile", "ft", "range", "finger", "motion"};
  auto row = [](std::string name, std::vector<std::string> sources, std::string method, std::string sim, bool refine,
                std::optional<PaperFigures> paper) {
    RowConfig r;
    r.name = std::move(name);
    r.sources = std::move(sources);
    r.force_method = std::move(method);
    r.simulator = std::move(sim);
    r.refine = refine;
    r.paper = paper;
    r.paper_method = paper.has_value() && r.sources.size() == 1;  // the single-modality rows of Table I
    return r;
  };
  // Table I of the paper: detected n/43, ε (cm), σ (cm).
  return {row("Tactile", {"tactile"}, "line_of_action", "off", false, PaperFigures{9, 43, 0.0125, 0.0020}),
          row("Force (paper_lines)", {"ft"}, "paper_lines", "off", false, PaperFigures{34, 43, 0.0537, 0.0118}),
          row("Force (line_of_action)", {"ft"}, "line_of_action", "off", false, std::nullopt),
          row("Range", {"range"}, "line_of_action", "off", false, PaperFigures{25, 43, 0.0374, 0.0073}),
          row("Finger pose", {"finger"}, "line_of_action", "off", false, std::nullopt),
          row("All", all, "line_of_action", "off", false, PaperFigures{39, 43, 0.0431, 0.0110}),
          row("All + Simulator (mean_pose)", all, "line_of_action", "mean_pose", false, PaperFigures{39, 43, 0.0333, 0.0111}),
          row("All + Simulator (sampled)", all, "line_of_action", "sampled", false, std::nullopt),
          row("All + Simulator + Refinement", all, "line_of_action", "sampled", true, std::nullopt)};
}

std::vector<Eigen::Vector3d> GenerateApproaches(int count, double azimuth_span_deg) {
  const double elevations[] = {0.0, 30.0, 55.0};
  std::vector<Eigen::Vector3d> out;
  const int per = (count + 2) / 3;
  for (int e = 0; e < 3 && static_cast<int>(out.size()) < count; ++e)
    for (int k = 0; k < per && static_cast<int>(out.size()) < count; ++k) {
      const double az = (per == 1 ? 0.0 : azimuth_span_deg * (static_cast<double>(k) / (per - 1) - 0.5)) * M_PI / 180;
      const double el = elevations[e] * M_PI / 180;
      out.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), -std::sin(el));
    }
  return out;
}

void PrepareTargets(const std::string& path, const std::string& key, std::vector<TouchTargetConfig>* targets) {
  CF_THROW_UNLESS(!targets->empty(), path, ": ", key, ": expected at least one object to touch");
  for (std::size_t i = 0; i < targets->size(); ++i) {
    TouchTargetConfig& t = (*targets)[i];
    const std::string k = key + "[" + std::to_string(i) + "]";
    CF_THROW_UNLESS(!t.object.empty(), path, ": ", k, ".object: expected an object name");
    if (t.approaches.empty()) {
      CF_THROW_UNLESS(t.directions > 0 && t.directions <= 100, path, ": ", k, ".directions: expected 1..100, got ", t.directions);
      CF_THROW_UNLESS(t.azimuth_span_deg >= 0 && t.azimuth_span_deg <= 180, path, ": ", k,
                      ".azimuth_span_deg: expected 0..180, got ", t.azimuth_span_deg);
      t.approaches = GenerateApproaches(t.directions, t.azimuth_span_deg);
    }
    for (Eigen::Vector3d& d : t.approaches) {
      CF_THROW_UNLESS(d.allFinite() && d.norm() > 1e-9, path, ": ", k, ".approaches: expected non-zero directions");
      d.normalize();
    }
  }
}

void ValidateMirrorErrors(const std::string& path, const std::string& key, const MirrorErrorConfig& e) {
  for (const auto& [name, value] : {std::pair<const char*, double>{"link_offset", e.link_offset},
                                    {"object_position_sigma", e.object_position_sigma},
                                    {"object_rotation_sigma_deg", e.object_rotation_sigma_deg},
                                    {"moved_min", e.moved_min}, {"moved_max", e.moved_max}})
    CF_THROW_UNLESS(std::isfinite(value) && value >= 0, path, ": ", key, ".", name, ": expected a finite value >= 0, got ", value);
  CF_THROW_UNLESS(e.moved_min <= e.moved_max, path, ": ", key, ": expected moved_min <= moved_max, got ", e.moved_min, " > ",
                  e.moved_max);
}

void ResolveScenarioFile(const std::string& path, const char* key, std::string* file) {
  CF_THROW_UNLESS(!file->empty(), path, ": ", key, ": expected a file path");
  if (std::filesystem::path(*file).is_relative())
    *file = (std::filesystem::absolute(path).parent_path() / *file).lexically_normal().string();
  std::error_code ec;  // a name too long for the system is "not found", not a throw
  CF_THROW_UNLESS(std::filesystem::exists(*file, ec), path, ": ", key, ": file not found: ", *file);
}

ScenarioConfig LoadScenario(const std::string& path) {
  ScenarioConfig c;
  ReadStrict(LoadYamlFile(path, "validation scenario"), path, &c);
  ResolveScenarioFile(path, "robot", &c.robot);
  ResolveScenarioFile(path, "objects", &c.objects);
  ResolveScenarioFile(path, "service", &c.service);
  PrepareTargets(path, "targets", &c.targets);
  ValidateMirrorErrors(path, "mirror_errors", c.mirror_errors);
  const ProtocolConfig& p = c.protocol;
  CF_THROW_UNLESS(p.speed > 0 && p.standoff > 0 && p.overshoot > 0 && p.hold >= 0 && p.settle >= 0, path,
                  ": protocol: speed, standoff and overshoot must be > 0, hold and settle >= 0");
  if (c.rows.empty()) c.rows = ContractRows();
  for (std::size_t i = 0; i < c.rows.size(); ++i) {
    const RowConfig& r = c.rows[i];
    const std::string key = "rows[" + std::to_string(i) + "]";
    CF_THROW_UNLESS(!r.name.empty() && !r.sources.empty(), path, ": ", key, ": expected a name and sources");
    CF_THROW_UNLESS(r.force_method == "line_of_action" || r.force_method == "paper_lines", path, ": ", key,
                    ".force_method: got '", r.force_method, "', expected line_of_action or paper_lines");
    CF_THROW_UNLESS(r.simulator == "off" || r.simulator == "mean_pose" || r.simulator == "sampled", path, ": ", key,
                    ".simulator: got '", r.simulator, "', expected off, mean_pose or sampled");
  }
  return c;
}

}  // namespace contactfusion::predictor
