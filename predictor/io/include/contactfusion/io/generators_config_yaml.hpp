#pragma once
/// @file
/// Generator configuration files (config/generators.yaml): strict YAML and validation.

#include <string>

#include "contactfusion/generators/generators_config.hpp"

namespace contactfusion::predictor {

/// Reads `path` strictly and validates. @throws LoadError naming file, line and key.
generators::GeneratorsConfig LoadGeneratorsConfig(const std::string& path);
/// The config as YAML; LoadGeneratorsConfig of it gives an equal config.
std::string SaveGeneratorsConfig(const generators::GeneratorsConfig& config);

}  // namespace contactfusion::predictor
