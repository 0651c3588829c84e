#pragma once
/// @file
/// The contacts' confidence model as a YAML file (config/confidence.yaml): read by the service
/// config's `confidence:` key, written by `contactfusion validate --fit-confidence`.

#include <string>

#include "contactfusion/prediction/contact_confidence.hpp"

namespace contactfusion::predictor {

/// @throws LoadError naming the file, line and key (unknown keys, non-finite weights).
ConfidenceConfig LoadConfidenceConfig(const std::string& path);

/// The model as YAML text with a comment header saying what it is; LoadConfidenceConfig reads it back.
std::string SaveConfidenceConfig(const ConfidenceConfig& config);

}  // namespace contactfusion::predictor
