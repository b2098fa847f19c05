// SPDX-License-Identifier: GPL-3.0-or-later
// The figures of `shadowkit bench`: plot_bench.py (matplotlib) run on the bench.json just
// written. Python and matplotlib are optional: without them bench still writes its JSON and
// says how to draw the figures later.
#pragma once

#include <filesystem>
#include <string>

#include "geom/error.hpp"

namespace tools {

struct FiguresDrawn {
  bool drawn = false;
  std::string why_not;  // when not drawn: one line on why, and the command that draws them
};

// Runs plot_bench.py on `bench_json`; it writes the figures beside it. The script is the
// installed one (share/shadowkit beside the executable's bin), else the source tree's. The
// interpreter is $SHADOWKIT_PYTHON when set, else the first of /usr/bin/python3 and python3
// on PATH that has matplotlib. Not drawn (no script, no interpreter with matplotlib) is not an
// error; the script failing is (kIo, with the last line it wrote to stderr).
geom::Result<FiguresDrawn> draw_figures(const std::filesystem::path& bench_json);

}  // namespace tools
