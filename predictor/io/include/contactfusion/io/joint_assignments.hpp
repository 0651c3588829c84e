#pragma once
/// @file
/// Joint positions written on a command line: "name=value,name=value".

#include <string>
#include <vector>

namespace contactfusion::predictor {

/// Splits `text` into names and values (rad or m); empty items are skipped.
/// @throws LoadError naming the item for "name" without "=value" or a value that is not a number.
void ParseJointAssignments(const std::string& text, std::vector<std::string>* names, std::vector<double>* values);

}  // namespace contactfusion::predictor
