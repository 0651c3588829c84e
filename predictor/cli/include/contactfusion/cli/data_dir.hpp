#pragma once
/// @file
/// Where the commands find their built-in data (config/, meshes/): beside the binary, so an
/// installed `contactfusion` works wherever it is and whatever happened to the clone; and the
/// commands' common check of their output paths.

#include <string>
#include <vector>

namespace contactfusion::predictor {

/// The data folder: $CONTACTFUSION_DATA_DIR when set, else `<binary>/../share/contactfusion`
/// (the install layout; the build tree mirrors it: build/bin, build/share/contactfusion).
/// @throws LoadError naming the folders tried when none holds config/.
std::string DataDir();

/// `relative` (e.g. "config/service.yaml") inside DataDir().
std::string DataFile(const std::string& relative);

/// The first of `outputs` that names the same existing file as `input` (through links and
/// different spellings), or empty: a command refuses to write over what it reads.
std::string OutputThatIsTheInput(const std::string& input, const std::vector<std::string>& outputs);

/// An output named twice among `outputs` (the same path, spelled alike or not), or empty: the
/// second writer would replace the first's file after a run that reported both written.
std::string OutputNamedTwice(const std::vector<std::string>& outputs);

}  // namespace contactfusion::predictor
