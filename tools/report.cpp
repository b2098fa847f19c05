// SPDX-License-Identifier: GPL-3.0-or-later
#include "report.hpp"

#include <unistd.h>

#include <cinttypes>

namespace tools {
namespace {

nlohmann::json position_json(const glm::dvec3& p) {
  return {p.x, p.y, p.z};
}

nlohmann::json sample_json(const geom::Sample& sample) {
  nlohmann::json j = {{"element", sample.element}, {"position", position_json(sample.position)}};
  if (sample.position2) j["position2"] = position_json(*sample.position2);
  return j;
}

std::string format_position(const glm::dvec3& p) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.6g, %.6g, %.6g)", p.x, p.y, p.z);
  return buffer;
}

std::string format_sample(const geom::Sample& sample) {
  std::string s = format_position(sample.position);
  if (sample.position2) {
    s += '-';
    s += format_position(*sample.position2);
  }
  return s;
}

// Human wording of each problem kind, for the verdict phrase.
std::string problem_phrase(const geom::ProblemReport& problem) {
  const std::string n = std::to_string(problem.count);
  switch (problem.kind) {
    case geom::Problem::kDegenerateFaces:
      return n + " degenerate faces";
    case geom::Problem::kDuplicateFaces:
      return n + " duplicate faces";
    case geom::Problem::kBoundaryEdges:
      return n + " boundary edges";
    case geom::Problem::kNonmanifoldEdges:
      return n + " non-manifold edges";
    case geom::Problem::kNonmanifoldVertices:
      return n + " non-manifold vertices";
    case geom::Problem::kInconsistentOrientation:
      return "inconsistent orientation";
    case geom::Problem::kInwardOrientation:
      return problem.count > 1 ? n + " shells oriented against their nesting" : "oriented inward";
    case geom::Problem::kSelfIntersections:
      return n + " self-intersecting face pairs";
    case geom::Problem::kEmpty:
      return "no faces";
  }
  return geom::problem_name(problem.kind);
}

}  // namespace

nlohmann::json report_json(const geom::ValidationReport& r) {
  nlohmann::json problems = nlohmann::json::array();
  for (const geom::ProblemReport& p : r.problems) {
    nlohmann::json samples = nlohmann::json::array();
    for (const geom::Sample& s : p.samples) samples.push_back(sample_json(s));
    problems.push_back(
        {{"kind", geom::problem_name(p.kind)}, {"count", p.count}, {"samples", samples}});
  }
  nlohmann::json j = {
      {"name", r.name},
      {"vertices", r.vertex_count},
      {"faces", r.face_count},
      {"merged_vertices", r.merged_vertex_count},
      {"degenerate_faces", r.degenerate_face_count},
      {"duplicate_faces", r.duplicate_face_count},
      {"boundary_edges", r.boundary_edge_count},
      {"boundary_loops", r.boundary_loop_count},
      {"nonmanifold_edges", r.nonmanifold_edge_count},
      {"nonmanifold_vertices", r.nonmanifold_vertex_count},
      {"orientation_consistent", r.orientation_consistent},
      {"outward", r.outward ? nlohmann::json(*r.outward) : nlohmann::json(nullptr)},
      {"misoriented_shells", r.misoriented_shell_count},
      {"signed_volume", r.signed_volume},
      {"components", r.component_count},
      {"self_intersecting_pairs", r.self_intersecting_pair_count
                                      ? nlohmann::json(*r.self_intersecting_pair_count)
                                      : nlohmann::json(nullptr)},
      {"valid_blocker", r.valid_blocker},
      {"problems", problems},
      {"meaning", geom::shadow_meaning(r)},
  };
  return j;
}

std::string verdict_text(const geom::ValidationReport& r) {
  if (r.valid_blocker) return "valid blocker";
  std::string s = "NOT a blocker: ";
  for (size_t i = 0; i < r.problems.size(); ++i) {
    if (i) s += ", ";
    s += problem_phrase(r.problems[i]);
  }
  return s;
}

void print_report(std::FILE* out, const geom::ValidationReport& r, int indent) {
  const std::string pad(indent, ' ');
  std::fprintf(out, "%smesh \"%s\": %zu vertices (%zu merged by position), %zu faces\n",
               pad.c_str(), r.name.c_str(), r.vertex_count, r.merged_vertex_count, r.face_count);
  auto row = [&](const char* label, const std::string& value) {
    std::fprintf(out, "%s  %-24s %s\n", pad.c_str(), label, value.c_str());
  };
  auto count_row = [&](const char* label, size_t value, geom::Problem kind) {
    std::string text = std::to_string(value);
    for (const geom::ProblemReport& p : r.problems) {
      if (p.kind != kind || p.samples.empty()) continue;
      text += "   at ";
      for (size_t i = 0; i < p.samples.size(); ++i) {
        if (i > 0) text += ", ";
        text += format_sample(p.samples[i]);
      }
    }
    row(label, text);
  };
  count_row("degenerate faces", r.degenerate_face_count, geom::Problem::kDegenerateFaces);
  count_row("duplicate faces", r.duplicate_face_count, geom::Problem::kDuplicateFaces);
  count_row("boundary edges", r.boundary_edge_count, geom::Problem::kBoundaryEdges);
  row("boundary loops", std::to_string(r.boundary_loop_count));
  count_row("non-manifold edges", r.nonmanifold_edge_count, geom::Problem::kNonmanifoldEdges);
  count_row("non-manifold vertices", r.nonmanifold_vertex_count,
            geom::Problem::kNonmanifoldVertices);
  std::string orientation = r.orientation_consistent ? "consistent" : "INCONSISTENT";
  for (const geom::ProblemReport& p : r.problems) {
    if (p.kind == geom::Problem::kInconsistentOrientation && !p.samples.empty()) {
      orientation += "   e.g. edge " + format_sample(p.samples.front());
    }
  }
  row("orientation", orientation);
  std::string outward = "n/a (not closed and consistent)";
  if (r.outward == true) outward = "yes";
  if (r.outward == false) {
    outward = r.component_count > 1
                  ? "NO (" + std::to_string(r.misoriented_shell_count) + " of " +
                        std::to_string(r.component_count) + " shells inside out for their nesting)"
                  : "NO (inside out)";
    for (const geom::ProblemReport& p : r.problems) {
      if (p.kind == geom::Problem::kInwardOrientation && !p.samples.empty()) {
        outward += "   e.g. face " + format_sample(p.samples.front());
      }
    }
  }
  row("outward", outward);
  row("components", std::to_string(r.component_count));
  if (r.self_intersecting_pair_count) {
    count_row("self-intersecting pairs", *r.self_intersecting_pair_count,
              geom::Problem::kSelfIntersections);
  } else {
    row("self-intersecting pairs", "not checked");
  }
  row("verdict", verdict_text(r));
  row("for shadows", geom::shadow_meaning(r));
}

bool progress_enabled() {
  return isatty(STDERR_FILENO) == 1;
}

}  // namespace tools
