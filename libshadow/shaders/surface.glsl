// A scene fragment's visible surface, shared by the G-buffer and the forward shading so that
// both see the same numbers. UNTEXTURED:
// the scene has no base colour texture (every draw would sample the 1x1 white one). CUTOUTS:
// the scene has glTF MASK materials, whose cut-outs the eye sees through.
in vec3 v_world;
flat in vec3 v_normal;
flat in vec3 v_albedo;
in vec3 v_shading_normal;
in vec2 v_uv;
flat in vec2 v_cutout;  // MASK: alpha factor, cutoff; cutoff < 0 never cuts out

uniform vec3 u_eye;
layout(binding = 0) uniform sampler2D u_base_color;  // sRGB texture, or 1x1 white

struct Surface {
  vec3 position;
  vec3 normal;            // geometric, turned toward the eye (what the mask's facing test reads)
  vec3 shading_normal;    // interpolated (not unit), turned with `normal`; zero: none
  vec3 albedo;
};

// A MASK material's fragment below its alpha cutoff is not there (glTF: the base colour
// factor's alpha times the base colour texture's).
void discard_cut_out() {
#ifdef CUTOUTS
  if (v_cutout.y < 0.0) return;
#ifdef UNTEXTURED
  float alpha = v_cutout.x;
#else
  float alpha = v_cutout.x * texture(u_base_color, v_uv).a;
#endif
  if (alpha < v_cutout.y) discard;
#endif
}

Surface visible_surface() {
  discard_cut_out();
  vec3 n = v_normal;
  // A back face is shaded as its front turned round, whether or not its material is
  // doubleSided: every surface here receives shadows, so none is culled.
  bool back = dot(n, u_eye - v_world) < 0.0;
  if (back) n = -n;
#ifdef UNTEXTURED
  vec3 base = vec3(1.0);
#else
  vec3 base = texture(u_base_color, v_uv).rgb;
#endif
  return Surface(v_world, n, back ? -v_shading_normal : v_shading_normal, v_albedo * base);
}
