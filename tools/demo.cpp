// SPDX-License-Identifier: GPL-3.0-or-later
// STUB
#include "command.hpp"
namespace tools {
std::function<int()> setup_demo(CLI::App&) { return [] { return 2; }; }
}
