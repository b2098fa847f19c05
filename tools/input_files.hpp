// SPDX-License-Identifier: GPL-3.0-or-later
// Expanding command-line inputs: files stay as given, directories become their mesh files.
#pragma once

#include <string>
#include <vector>

namespace tools {

// Appends each input to `files`; a directory contributes every file under it with a
// loadable extension, sorted. Prints a one-line error and returns false for an input that
// does not exist.
bool expand_inputs(const std::vector<std::string>& inputs, std::vector<std::string>& files);

}  // namespace tools
