#pragma once
/// @file
/// The configuration of `contactfusion fuse`: integrator and condenser, from YAML
/// (config/integrator.yaml documents every key).

#include <string>
#include <vector>

#include "contactfusion/fusion/condenser.hpp"
#include "contactfusion/fusion/integrator.hpp"

namespace contactfusion::predictor {

struct FuseConfig {
  fusion::IntegratorSpec integrator;
  fusion::CondenserSpec condenser;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("integrator", &integrator);
    a->Visit("condenser", &condenser);
  }
};

/// Loads `path` (an empty path: all defaults), applies `overrides` ("dotted.key=value",
/// the value parsed as YAML), reads strictly and validates.
/// @throws LoadError listing every problem as `FILE:LINE: key: got …, expected …`
///         (`--set key=value: …` for an override).
FuseConfig LoadFuseConfig(const std::string& path, const std::vector<std::string>& overrides = {});

/// The config as YAML text; LoadFuseConfig of it gives an equal config.
std::string SaveFuseConfig(const FuseConfig& config);

/// Reads one source's settings from YAML (or JSON) text, strictly, starting from
/// `defaults`. `where` prefixes messages ("in.jsonl:7: settings"). Problems are appended to
/// `errors`; on any problem the returned settings must not be used.
fusion::SourceSettings ParseSourceSettings(const std::string& text, const std::string& where,
                                           const fusion::SourceSettings& defaults,
                                           std::vector<std::string>* errors);

}  // namespace contactfusion::predictor
