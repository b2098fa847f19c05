# shadow_embed_shaders(OUTPUT src...): a build step that turns GLSL files into one .cpp holding
# them as raw string literals (shadow::gl::embedded_shaders()), rebuilt when any source changes.
set(SHADOW_EMBED_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/embed_shaders_run.cmake)
function(shadow_embed_shaders output)
  set(abs_sources)
  foreach(src ${ARGN})
    list(APPEND abs_sources ${CMAKE_CURRENT_SOURCE_DIR}/${src})
  endforeach()
  string(REPLACE ";" "|" joined "${abs_sources}")
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${output} "-DSOURCES=${joined}" -P ${SHADOW_EMBED_SCRIPT}
    DEPENDS ${abs_sources} ${SHADOW_EMBED_SCRIPT}
    COMMENT "Embedding GLSL shaders"
    VERBATIM)
endfunction()
