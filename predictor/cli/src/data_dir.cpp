#include "contactfusion/cli/data_dir.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "contactfusion/common/error.hpp"

namespace contactfusion::predictor {

namespace fs = std::filesystem;

std::string DataDir() {
  if (const char* env = std::getenv("CONTACTFUSION_DATA_DIR"); env != nullptr && *env != '\0') {
    std::error_code ec;
    CF_THROW_UNLESS(fs::is_directory(fs::path(env) / "config", ec), "CONTACTFUSION_DATA_DIR=", env,
                    ": expected a folder holding config/ (the share/contactfusion of an install)");
    return env;
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  CF_THROW_UNLESS(!ec, "cannot find the contactfusion binary's folder (/proc/self/exe: ", ec.message(),
                  "); set CONTACTFUSION_DATA_DIR to the share/contactfusion folder");
  const fs::path dir = (exe.parent_path() / ".." / "share" / "contactfusion").lexically_normal();
  CF_THROW_UNLESS(fs::is_directory(dir / "config"), dir.string(),
                  ": no built-in data here (expected config/ beside the binary's ../share/contactfusion); "
                  "set CONTACTFUSION_DATA_DIR or give the file explicitly");
  return dir.string();
}

std::string DataFile(const std::string& relative) { return (fs::path(DataDir()) / relative).string(); }

std::string OutputThatIsTheInput(const std::string& input, const std::vector<std::string>& outputs) {
  if (input.empty() || input == "-") return {};
  for (const std::string& out : outputs) {
    std::error_code ec;
    if (!out.empty() && out != "-" && fs::equivalent(input, out, ec) && !ec) return out;
  }
  return {};
}

std::string OutputNamedTwice(const std::vector<std::string>& outputs) {
  std::vector<fs::path> seen;
  for (const std::string& out : outputs) {
    if (out.empty() || out == "-") continue;
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(fs::absolute(out), ec);  // absolute: a relative name with no existing part stays relative
    for (const fs::path& s : seen)
      if (s == p) return out;
    seen.push_back(p);
  }
  return {};
}

}  // namespace contactfusion::predictor
