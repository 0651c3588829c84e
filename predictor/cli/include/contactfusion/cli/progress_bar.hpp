#pragma once
/// @file
/// A progress bar on standard error, drawn only when standard error is a terminal: a log
/// file (`bash scripts/main.sh 2> log`) gets no carriage-return lines.

#include <functional>
#include <iosfwd>
#include <string>

namespace contactfusion::predictor {

/// True when file descriptor 2 is a terminal.
bool StderrIsTerminal();

/// A callback (fraction in [0, 1], what is being done) that redraws a bar on `err`, or an
/// empty function when `enabled` is false. `Finish` ends the bar's line.
class ProgressBar {
 public:
  ProgressBar(std::ostream* err, bool enabled) : err_(err), enabled_(enabled) {}
  std::function<void(double, const std::string&)> Callback();
  void Finish();

 private:
  std::ostream* err_;
  bool enabled_;
  bool drawn_{false};
};

}  // namespace contactfusion::predictor
