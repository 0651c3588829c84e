#pragma once
/// @file
/// Where the commands find their built-in data (config/, meshes/): beside the binary, so an
/// installed `contactfusion` works wherever it is and whatever happened to the clone.

#include <string>

namespace contactfusion::predictor {

/// The data folder: $CONTACTFUSION_DATA_DIR when set, else `<binary>/../share/contactfusion`
/// (the install layout; the build tree mirrors it: build/bin, build/share/contactfusion).
/// @throws LoadError naming the folders tried when none holds config/.
std::string DataDir();

/// `relative` (e.g. "config/service.yaml") inside DataDir().
std::string DataFile(const std::string& relative);

}  // namespace contactfusion::predictor
