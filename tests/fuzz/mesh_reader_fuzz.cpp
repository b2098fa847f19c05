// SPDX-License-Identifier: GPL-3.0-or-later
// One mesh reader (OBJ, PLY, OFF or STL: SHADOWKIT_FUZZ_READER names it at build time) on
// the fuzzer's bytes, handed over as geom::load hands over a file's.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "io/io_internal.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // load() refuses an empty file before any reader sees it.
  if (size == 0) return 0;
  // A std::string, as io::read_file gives: the text readers rely on its trailing '\0'.
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  fuzz::check_result(geom::io::SHADOWKIT_FUZZ_READER(bytes, "fuzz-input"));
  return 0;
}
