#include "contactfusion/io/joint_assignments.hpp"

#include <cstdlib>
#include <sstream>

#include "contactfusion/common/error.hpp"

namespace contactfusion::predictor {

void ParseJointAssignments(const std::string& text, std::vector<std::string>* names, std::vector<double>* values) {
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    CF_THROW_UNLESS(eq != std::string::npos && eq > 0, "--joints: '", item, "': expected name=value");
    char* end = nullptr;
    const std::string number = item.substr(eq + 1);
    const double v = std::strtod(number.c_str(), &end);
    CF_THROW_UNLESS(!number.empty() && end != nullptr && *end == '\0', "--joints: '", item, "': '", number,
                    "' is not a number");
    names->push_back(item.substr(0, eq));
    values->push_back(v);
  }
}

}  // namespace contactfusion::predictor
