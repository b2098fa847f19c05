// SPDX-License-Identifier: GPL-3.0-or-later
// shadowkit repair IN -o OUT: turn a broken mesh into a valid blocker, or say why not.
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_util.hpp"
#include "command.hpp"
#include "geom/io.hpp"
#include "geom/repair.hpp"
#include "geom/scene.hpp"
#include "geom/scene_writer.hpp"
#include "geom/validate.hpp"
#include "report.hpp"

namespace tools {
namespace {

namespace fs = std::filesystem;

struct RepairCliOptions {
  std::string input;
  std::string output;
  double weld_tolerance = 0.0;
  size_t max_hole_edges = 1000;
  bool fair = false;
  bool no_self_intersections = false;
  double self_intersection_budget = 5.0;
  double self_intersection_envelope = 0.0;
  bool keep_largest = false;
  double max_deviation = 0.005;
  bool allow_drop = false;
  std::optional<std::string> wrap;  // "" (the defaults) or "ALPHA,OFFSET"
  bool json = false;
};

struct MeshOutcome {
  std::string name;
  geom::ValidationReport before;
  geom::RepairResult result;
};

bool is_scene_format(const std::string& ext) {
  return ext == ".glb" || ext == ".gltf";
}

bool is_writable_format(const std::string& ext) {
  return is_scene_format(ext) || ext == ".obj" || ext == ".ply" || ext == ".off" || ext == ".stl";
}

// Every instance of every repaired mesh in world space, as one mesh (for formats that
// hold a single mesh). Mirroring instances keep outward winding (world_mesh flips them).
geom::Mesh merge_world(const geom::Scene& scene) {
  geom::Mesh merged;
  for (const geom::Instance& instance : scene.instances) {
    const geom::Mesh part = geom::world_mesh(scene, instance);
    const uint32_t base = static_cast<uint32_t>(merged.positions.size());
    merged.positions.insert(merged.positions.end(), part.positions.begin(), part.positions.end());
    for (uint32_t i : part.indices) merged.indices.push_back(base + i);
  }
  merged.name = scene.meshes.size() == 1 ? scene.meshes[0].name : "merged";
  return merged;
}

bool is_identity(const glm::dmat4& m) {
  return m == glm::dmat4(1.0);
}

// Why `check` would reject the file at `path` (every mesh of it validated as written),
// or empty when it accepts it.
std::string written_file_reason(const fs::path& path) {
  const geom::Result<geom::Scene> written = geom::load(path);
  if (!written) return "the written file cannot be read back: " + written.error().message;
  std::string reason;
  for (const geom::Mesh& mesh : written->meshes) {
    const geom::ValidationReport report = geom::validate(mesh);
    if (report.valid_blocker) continue;
    if (!reason.empty()) reason += "; ";
    reason += "as written, mesh '" + mesh.name + "' is " + verdict_text(report);
  }
  return reason;
}

// Step counts summed over meshes, in first-seen order (the pipeline's order).
std::vector<geom::RepairStep> total_steps(const std::vector<MeshOutcome>& outcomes) {
  std::vector<geom::RepairStep> total;
  std::map<std::string, size_t> slot;
  for (const MeshOutcome& o : outcomes) {
    for (const geom::RepairStep& s : o.result.steps) {
      auto [it, inserted] = slot.emplace(s.step, total.size());
      if (inserted) total.push_back({s.step, 0});
      total[it->second].count += s.count;
    }
  }
  return total;
}

nlohmann::json steps_json(const std::vector<geom::RepairStep>& steps) {
  nlohmann::json array = nlohmann::json::array();
  for (const geom::RepairStep& s : steps) array.push_back({{"step", s.step}, {"count", s.count}});
  return array;
}

// What each step key means, for the table (the JSON keeps the bare keys).
const char* step_label(const std::string& step) {
  static const std::map<std::string, const char*> kLabels = {
      {"weld", "vertices welded (bit-identical positions)"},
      {"weld_tolerance", "vertices welded (within --weld-tolerance)"},
      {"remove_degenerate", "faces removed: repeated corner (zero area)"},
      {"remove_duplicate", "faces removed: duplicate of an earlier face"},
      {"remove_internal_faces", "faces removed: both sides of a wall between two volumes"},
      {"drop_components", "components dropped (--keep-largest)"},
      {"drop_component_faces", "faces dropped with them"},
      {"remove_unreferenced_vertices", "unreferenced vertices removed"},
      {"orient", "faces re-oriented to agree with their neighbours"},
      {"split_nonmanifold", "vertices duplicated to split non-manifold spots"},
      {"collapse_degenerate", "zero-area faces collapsed (needles, caps)"},
      {"stitch", "border edge pairs stitched"},
      {"split_nonmanifold_vertices", "non-manifold vertices split after stitching"},
      {"fill_holes", "holes filled"},
      {"fill_hole_faces", "faces added by hole patches"},
      {"fill_holes_fan", "of those holes: closed by a refined centroid fan (CGAL failed)"},
      {"open_sheets", "open sheets left open (cannot bound a volume)"},
      {"remove_debris", "stray open pieces removed (no volume, under 1% of the area)"},
      {"union_crossing_shells", "crossing closed shells replaced by their union"},
      {"autorefine_crossings", "self-intersecting face pairs resolved to the outer surface"},
      {"remove_self_intersections", "self-intersecting face pairs removed"},
      {"remove_self_intersections_enveloped",
       "removal redone with refills held within 0.5% of the diagonal (1 = yes)"},
      {"remove_self_intersections_stopped", "removal stopped: time budget spent (1 = yes)"},
      {"split_removal_pinches", "vertices where two refills touch, split"},
      {"orient_outward", "faces flipped to face outward"},
      {"separate_split_vertices", "split vertex copies pulled apart"},
      {"round_to_float", "vertices rounded to float32 (the output format's precision)"},
      {"repair_after_rounding", "rounds of the steps again, where rounding broke the mesh"},
      {"alpha_wrap", "faces of the alpha wrap that replaced the result (--wrap)"},
  };
  auto it = kLabels.find(step);
  return it == kLabels.end() ? "" : it->second;
}

nlohmann::json fidelity_json(const geom::ShapeFidelity& f) {
  nlohmann::json parts = nlohmann::json::array();
  for (const geom::DroppedPart& p : f.dropped_parts) {
    parts.push_back({{"faces", p.face_count},
                     {"area_share", p.area_share},
                     {"position", {p.position.x, p.position.y, p.position.z}}});
  }
  return {{"hausdorff", f.hausdorff},
          {"input_to_output", f.reference_to_result},
          {"output_to_input", f.result_to_reference},
          {"error_bound", f.error_bound},
          {"volume_change", f.volume_change ? nlohmann::json(*f.volume_change) : nullptr},
          {"area_change", f.area_change},
          {"dropped_area", f.dropped_area_share},
          {"dropped_parts", parts}};
}

std::string percent(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%+.2f%%", 100.0 * fraction);
  return text;
}

// "shape kept: yes (Hausdorff 0.01% of the diagonal, limit 0.50%; volume +0.10%; ...)"
std::string shape_line(const geom::RepairResult& r, double max_deviation) {
  const geom::ShapeFidelity& f = r.fidelity;
  char text[160];
  std::snprintf(text, sizeof text, "Hausdorff %.3f%% of the diagonal (limit %.3f%%)",
                100.0 * f.hausdorff, 100.0 * max_deviation);
  std::string line = text;
  if (f.volume_change) line += "; volume " + percent(*f.volume_change);
  line += "; area " + percent(f.area_change);
  std::snprintf(text, sizeof text, "; dropped %.2f%% of the area in %zu part(s)",
                100.0 * f.dropped_area_share, f.dropped_parts.size());
  line += text;
  return (r.shape_kept ? "yes (" : "NO (") + line + ")";
}

void print_outcome(const MeshOutcome& o, double max_deviation) {
  std::printf("mesh \"%s\"\n", o.name.c_str());
  std::printf("  before: %s (%zu vertices, %zu faces)\n", verdict_text(o.before).c_str(),
              o.before.vertex_count, o.before.face_count);
  std::printf("  %-33s %7s  %s\n", "step", "count", "what");
  for (const geom::RepairStep& s : o.result.steps) {
    std::printf("  %-33s %7zu  %s\n", s.step.c_str(), s.count, step_label(s.step));
  }
  std::printf("  after:  %s (%zu vertices, %zu faces)%s\n", verdict_text(o.result.report).c_str(),
              o.result.mesh.vertex_count(), o.result.mesh.face_count(),
              o.result.wrapped ? ", the alpha wrap of the input (--wrap)" : "");
  std::printf("  valid blocker: %s\n",
              o.result.valid_blocker ? "yes" : ("NO (" + o.result.reason + ")").c_str());
  std::printf("  shape kept:    %s\n", shape_line(o.result, max_deviation).c_str());
  for (const geom::DroppedPart& p : o.result.fidelity.dropped_parts) {
    std::printf("    dropped part: %zu faces, %.2f%% of the area, near (%g, %g, %g)\n",
                p.face_count, 100.0 * p.area_share, p.position.x, p.position.y, p.position.z);
  }
  if (!o.result.shape_kept) std::printf("    why: %s\n", o.result.shape_reason.c_str());
}

// --wrap's value: empty for the defaults, else "ALPHA,OFFSET" as fractions of the diagonal.
std::optional<geom::RepairOptions::Wrap> parse_wrap(const std::string& spec, std::string& error) {
  geom::RepairOptions::Wrap wrap;
  if (spec.empty()) return wrap;
  char tail = 0;
  if (std::sscanf(spec.c_str(), "%lf,%lf%c", &wrap.alpha, &wrap.offset, &tail) != 2 ||
      !(wrap.alpha > 0.0) || !(wrap.offset > 0.0) || wrap.alpha > 1.0 || wrap.offset > 1.0) {
    error = "--wrap '" + spec +
            "': expected ALPHA,OFFSET, two fractions of the bounding-box diagonal in (0, 1]";
    return std::nullopt;
  }
  return wrap;
}

// `--wrap IN -o OUT`: the optional value CLI11 took for --wrap is the input file.
RepairCliOptions wrap_value_is_input(RepairCliOptions opts) {
  std::string not_a_spec;
  if (opts.input.empty() && opts.wrap && !opts.wrap->empty() &&
      !parse_wrap(*opts.wrap, not_a_spec)) {
    opts.input = *opts.wrap;
    opts.wrap = "";
  }
  return opts;
}

int run_repair(const RepairCliOptions& given) {
  const RepairCliOptions opts = wrap_value_is_input(given);
  if (opts.input.empty()) {
    std::fprintf(stderr,
                 "shadowkit repair: the input file is missing (shadowkit repair IN -o OUT)\n");
    return kExitBadInput;
  }
  const fs::path in = opts.input, out = opts.output;
  if (auto refused = refuse_outputs(opts.input, {{"-o", opts.output}})) {
    std::fprintf(stderr, "shadowkit repair: %s\n", refused->c_str());
    return kExitBadInput;
  }
  const std::string out_ext = geom::extension_of(out);
  if (!is_writable_format(out_ext)) {
    std::fprintf(stderr,
                 "shadowkit repair: %s: unknown output format '%s' (use .obj .ply .off .stl "
                 ".glb .gltf)\n",
                 opts.output.c_str(), out_ext.c_str());
    return kExitBadInput;
  }
  geom::Result<geom::Scene> loaded = geom::load(in);
  if (!loaded) {
    std::fprintf(stderr, "shadowkit repair: %s\n", loaded.error().to_string().c_str());
    return kExitBadInput;
  }
  geom::Scene scene = std::move(loaded.value());
  if (scene.meshes.empty()) {
    std::fprintf(stderr, "shadowkit repair: %s: no triangle meshes to repair\n",
                 opts.input.c_str());
    return kExitBadInput;
  }

  geom::RepairOptions options{.weld_tolerance = opts.weld_tolerance,
                              .max_hole_edges = opts.max_hole_edges,
                              .fair_patches = opts.fair,
                              .remove_self_intersections = !opts.no_self_intersections,
                              .self_intersection_budget_s = opts.self_intersection_budget,
                              .self_intersection_envelope = opts.self_intersection_envelope,
                              .keep_largest = opts.keep_largest,
                              .float_positions = geom::stores_float_positions(out),
                              .max_deviation = opts.max_deviation,
                              .allow_drop = opts.allow_drop || opts.keep_largest};
  if (opts.wrap) {
    std::string error;
    options.wrap = parse_wrap(*opts.wrap, error);
    if (!options.wrap) {
      std::fprintf(stderr, "shadowkit repair: %s\n", error.c_str());
      return kExitBadInput;
    }
  }
  const bool progress = progress_enabled();
  std::vector<MeshOutcome> outcomes;
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    if (progress) {
      std::fprintf(stderr, "\rrepairing mesh %zu/%zu (%zu faces)...", i + 1, scene.meshes.size(),
                   scene.meshes[i].face_count());
    }
    MeshOutcome o;
    o.name = scene.meshes[i].name;
    o.before = geom::validate(scene.meshes[i]);
    o.result = geom::repair(scene.meshes[i], options);
    outcomes.push_back(std::move(o));
  }
  if (progress) std::fprintf(stderr, "\r\033[K");

  // A crashed step leaves nothing to write: report it, exit 1, and write no file.
  for (const MeshOutcome& o : outcomes) {
    if (o.result.failed_step.empty()) continue;
    std::fprintf(stderr, "shadowkit repair: %s: mesh '%s': %s; nothing written\n",
                 opts.input.c_str(), o.name.c_str(), o.result.reason.c_str());
    if (opts.json) {
      const nlohmann::json doc = {{"input", opts.input},    {"output", nullptr},
                                  {"valid_blocker", false}, {"failed_step", o.result.failed_step},
                                  {"mesh", o.name},         {"reason", o.result.reason}};
      std::printf("%s\n", doc.dump(2).c_str());
    }
    return kExitInvalid;
  }

  // Write: scenes keep their meshes apart; single-mesh formats get one merged mesh.
  std::string note;
  for (size_t i = 0; i < outcomes.size(); ++i) scene.meshes[i] = outcomes[i].result.mesh;
  geom::Status written;
  if (is_scene_format(out_ext)) {
    written = geom::save_scene(scene, out);
  } else if (scene.meshes.size() == 1 && scene.instances.size() == 1 &&
             is_identity(scene.instances[0].world_from_object)) {
    written = geom::save_mesh(scene.meshes[0], out);
  } else {
    note = "merged " + std::to_string(scene.meshes.size()) + " mesh(es), " +
           std::to_string(scene.instances.size()) + " instance(s), into one world-space mesh (" +
           out_ext + " holds one mesh)";
    written = geom::save_mesh(merge_world(scene), out);
  }
  if (!written) {
    std::fprintf(stderr, "shadowkit repair: %s\n", written.error().to_string().c_str());
    return kExitBadInput;
  }

  bool all_valid = true, all_kept = true;
  std::string reason, shape_reason;
  auto add_reason = [&](std::string& to, const MeshOutcome& o, const std::string& why) {
    if (!to.empty()) to += "; ";
    to += outcomes.size() == 1 ? why : o.name + ": " + why;
  };
  for (const MeshOutcome& o : outcomes) {
    all_valid = all_valid && o.result.valid_blocker;
    all_kept = all_kept && o.result.shape_kept;
    if (!o.result.valid_blocker) add_reason(reason, o, o.result.reason);
    if (!o.result.shape_kept) add_reason(shape_reason, o, o.result.shape_reason);
  }
  // The verdict is about the file written, as `check` will read it: instances merged into
  // one mesh can cross each other, and a format may store less precision than repair used.
  if (all_valid) {
    const std::string written_reason = written_file_reason(out);
    if (!written_reason.empty()) {
      all_valid = false;
      reason = written_reason;
    }
  }
  if (opts.json) {
    nlohmann::json meshes = nlohmann::json::array();
    for (const MeshOutcome& o : outcomes) {
      meshes.push_back({{"name", o.name},
                        {"steps", steps_json(o.result.steps)},
                        {"valid_blocker", o.result.valid_blocker},
                        {"reason", o.result.reason},
                        {"shape_kept", o.result.shape_kept},
                        {"shape_reason", o.result.shape_reason},
                        {"fidelity", fidelity_json(o.result.fidelity)},
                        {"wrapped", o.result.wrapped},
                        {"bounds_change", o.result.bounds_change},
                        {"before", report_json(o.before)},
                        {"after", report_json(o.result.report)}});
    }
    nlohmann::json doc = {{"input", opts.input},
                          {"output", opts.output},
                          {"steps", steps_json(total_steps(outcomes))},
                          {"valid_blocker", all_valid},
                          {"reason", reason},
                          {"shape_kept", all_kept},
                          {"shape_reason", shape_reason},
                          {"meshes", meshes},
                          {"warnings", scene.warnings}};
    if (!note.empty()) doc["note"] = note;
    std::printf("%s\n", doc.dump(2).c_str());
  } else {
    std::printf("repair %s -> %s\n", opts.input.c_str(), opts.output.c_str());
    for (const std::string& w : scene.warnings) std::printf("  warning: %s\n", w.c_str());
    for (const MeshOutcome& o : outcomes) print_outcome(o, opts.max_deviation);
    if (!note.empty()) std::printf("note: %s\n", note.c_str());
    std::printf("valid blocker: %s\n", all_valid ? "yes" : ("NO (" + reason + ")").c_str());
    std::printf("shape kept:    %s\n", all_kept ? "yes" : ("NO (" + shape_reason + ")").c_str());
    std::printf(
        "result: %s, written to %s\n",
        all_valid && all_kept ? "repaired" : "NOT accepted (exit 1; see the two lines above)",
        opts.output.c_str());
  }
  return all_valid && all_kept ? kExitOk : kExitInvalid;
}

}  // namespace

std::function<int()> setup_repair(CLI::App& app) {
  auto opts = std::make_shared<RepairCliOptions>();
  app.description(
      "Repair a mesh into a valid shadow-volume blocker, or say why that is not possible.\n"
      "The input is never modified; OUT is written atomically, its format by extension\n"
      "(.obj .ply .off .stl .glb .gltf). Every step reports how many elements it touched:\n"
      "  weld                 merge vertices with bit-identical positions, then (with\n"
      "                       --weld-tolerance T) vertices closer than T\n"
      "  remove_degenerate    drop faces with a repeated corner; remove_duplicate: drop faces\n"
      "                       with the same three corners as an earlier face\n"
      "  remove_internal_faces  drop both copies of a face stored with both windings\n"
      "                       between two volumes (two solids glued on a face)\n"
      "  orient               orient the polygon soup consistently (CGAL); vertices at\n"
      "                       non-manifold spots are duplicated (split_nonmanifold)\n"
      "  collapse_degenerate  collapse zero-area needles and caps on the half-edge mesh\n"
      "  stitch               join border edges whose ends coincide\n"
      "  fill_holes           triangulate and refine each hole, smallest first; holes over\n"
      "                       --max-hole-edges stay open; --fair also fairs the patches\n"
      "                       (smoother, but they can bulge); a loop CGAL cannot fill gets a\n"
      "                       refined centroid fan (fill_holes_fan). A part that still bounds no\n"
      "                       volume (a flat sheet) is left open: \"open sheet\"\n"
      "  remove_debris        drop such open pieces that hold under 1% of the area (lone\n"
      "                       triangles, slivers; counted)\n"
      "  union_crossing_shells  closed shells that cross each other become their union\n"
      "                       (exact corefinement; the outer shape is kept)\n"
      "  autorefine_crossings  a shell that crosses itself becomes its outer surface: faces\n"
      "                       cut along the crossings (exact), the inner patches dropped;\n"
      "                       run apart (CGAL's code is experimental), kept if the box stays\n"
      "  remove_self_intersections  what is left: cut out and refill intersecting regions\n"
      "                       (CGAL; may change the shape there); stops\n"
      "                       after --self-intersection-budget seconds (reported). When its\n"
      "                       result still crosses itself, is open or moved the box, the\n"
      "                       filling and removal are redone with the refills held within\n"
      "                       0.5% of the diagonal (remove_self_intersections_enveloped), and\n"
      "                       that result kept when it is closed, uncrossed and in the box;\n"
      "                       vertices where two refills touch are split (split_removal_pinches)\n"
      "  orient_outward       flip shells that enclose negative volume (nested shells by\n"
      "                       nesting)\n"
      "  separate_split_vertices  pull split vertex copies ~1e-7 of the size apart, so a\n"
      "                       position-based check sees the split\n"
      "  round_to_float       for .glb .gltf .stl (float32 positions): round the result as\n"
      "                       the file will store it; what rounding breaks (collinear\n"
      "                       faces, surfaces that come to cross) the steps repair again\n"
      "                       (repair_after_rounding: rounds, at most 3)\n"
      "  alpha_wrap           with --wrap, when the steps give no valid blocker with the shape\n"
      "                       kept: CGAL's 3D alpha wrap of the input instead (closed,\n"
      "                       manifold, outward, free of self-intersections by construction)\n"
      "Two verdicts, apart, each its own line and JSON key:\n"
      "  valid blocker  the result as the file stores it passes `shadowkit check`\n"
      "  shape kept     two-sided Hausdorff distance to the input (CGAL's bounded-error\n"
      "                 one) within --max-deviation of the diagonal (default 0.5%), and at\n"
      "                 most 1% of the input's area dropped (every dropped part is listed\n"
      "                 with its faces and share of the area; --allow-drop accepts them);\n"
      "                 volume and area change are reported too\n"
      "--keep-largest drops every component but the largest (counted; implies --allow-drop);\n"
      "nothing else is deleted without being counted. A glTF with\n"
      "several meshes: each is repaired; .glb/.gltf keep them apart, single-mesh formats\n"
      "get them merged in world space (the report says so). The verdict is `check`'s on the\n"
      "file written: merged instances that cross each other make it NOT a valid blocker.\n"
      "The half-edge steps of each mesh run in a child process, and CGAL's Booleans only on\n"
      "operands that meet their preconditions: a crash or hang inside a step ends the\n"
      "repair with that step named, exit 1, and nothing written.\n\n"
      "Exit codes: 0 the written file is a valid blocker and the shape is kept, 1 either is\n"
      "not (OUT is still written and the reasons printed) or a step crashed (nothing\n"
      "written), 2 unreadable input, OUT == IN, or bad usage.\n\n"
      "Examples:\n"
      "  shadowkit repair bunny.obj -o bunny_fixed.ply\n"
      "  shadowkit repair --json --weld-tolerance 1e-5 part.stl -o part_fixed.stl\n"
      "  shadowkit repair --wrap scene.glb -o blockers.glb        (open surfaces: wrap them)\n"
      "  shadowkit repair --wrap 0.005,0.001 lamp.gltf -o lamp.glb");
  // Not required here: `--wrap IN -o OUT` gives --wrap's optional value the input's name
  // (CLI11 takes it greedily); run_repair hands it back (wrap_value_is_input).
  app.add_option("input", opts->input, "Mesh or scene file to repair");
  app.add_option("-o,--output", opts->output, "Output file (format by extension)")->required();
  app.add_option("--weld-tolerance", opts->weld_tolerance,
                 "Also merge vertices closer than this (model units; 0: exact only)")
      ->default_val(0.0)
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-hole-edges", opts->max_hole_edges,
                 "Leave holes with more boundary edges than this open")
      ->default_val(1000)
      ->check(CLI::PositiveNumber);
  app.add_flag("--fair", opts->fair, "Fair hole patches (smooth; may bulge past the hole)");
  app.add_flag("--no-self-intersections", opts->no_self_intersections,
               "Skip self-intersection removal");
  app.add_option("--self-intersection-budget", opts->self_intersection_budget,
                 "Seconds self-intersection removal may run before it stops (reported); the "
                 "enveloped second attempt gets as many again")
      ->default_val(5.0)
      ->check(CLI::NonNegativeNumber);
  app.add_option("--self-intersection-envelope", opts->self_intersection_envelope,
                 "Keep a remeshed region only within this fraction of the diagonal (0: off)")
      ->default_val(0.0)
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--keep-largest", opts->keep_largest,
               "Keep only the largest connected component (drops are counted)");
  app.add_option("--max-deviation", opts->max_deviation,
                 "Largest Hausdorff distance to the input the shape may move, as a fraction of "
                 "the bounding-box diagonal")
      ->default_val(0.005)
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--allow-drop", opts->allow_drop,
               "Accept a result that dropped more than 1% of the input's area (still listed)");
  app.add_option("--wrap", opts->wrap,
                 "When the steps fail, alpha-wrap the input instead (CGAL); optional "
                 "ALPHA,OFFSET as fractions of the diagonal (default 0.01,0.002)")
      ->expected(0, 1)
      ->default_str("");
  app.add_flag("--json", opts->json,
               "Print {input, output, steps, valid_blocker, reason, shape_kept, shape_reason, "
               "meshes} as JSON");
  return [opts] { return run_repair(*opts); };
}

}  // namespace tools
