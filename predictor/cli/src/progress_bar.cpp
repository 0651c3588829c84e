#include "contactfusion/cli/progress_bar.hpp"

#include <unistd.h>

#include <ostream>

namespace contactfusion::predictor {

bool StderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

std::function<void(double, const std::string&)> ProgressBar::Callback() {
  if (!enabled_) return {};
  return [this](double fraction, const std::string& what) {
    const int width = 30, filled = static_cast<int>(fraction * width + 0.5);
    *err_ << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
          << std::string(static_cast<std::size_t>(width - filled), '.') << "] " << static_cast<int>(fraction * 100 + 0.5)
          << "% " << what << "        " << std::flush;
    drawn_ = true;
  };
}

void ProgressBar::Finish() {
  if (drawn_) *err_ << "\n";
  drawn_ = false;
}

}  // namespace contactfusion::predictor
