# Script mode (cmake -P): writes OUTPUT, a .cpp with every file of SOURCES ('|'-separated) as
# {file name, raw string literal}. The delimiter cannot occur in GLSL.
string(REPLACE "|" ";" sources "${SOURCES}")
set(body "")
foreach(src ${sources})
  get_filename_component(name ${src} NAME)
  file(READ ${src} text)
  string(APPEND body "    {\"${name}\", R\"shadowkit_glsl(${text})shadowkit_glsl\"},\n")
endforeach()
set(content "// Generated from libshadow/shaders by embed_shaders_run.cmake. Do not edit.
#include \"gl/shader_sources.hpp\"

namespace shadow::gl {

std::span<const ShaderSource> embedded_shaders() {
  static const ShaderSource kShaders[] = {
${body}  };
  return kShaders;
}

}  // namespace shadow::gl
")
# Write only when changed, so an unchanged shader set does not rebuild the library.
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
  if(old STREQUAL content)
    return()
  endif()
endif()
file(WRITE ${OUTPUT} "${content}")
