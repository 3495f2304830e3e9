// `ttool library add-mesh`: a mesh made elsewhere (scanner, CAD, a downloaded model) enters the
// library only after mesh QA, scaled to millimetres and recorded with source `imported`.
#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <vector>

#include "commands.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/library.hpp"
#include "ttool/core/mesh_io.hpp"
#include "ttool/core/pose.hpp"
#include "ttool/core/sha256.hpp"
#include "ttool/mesh/canonical_frame.hpp"
#include "ttool/mesh/mesh_qa.hpp"

namespace ttool::cli {

namespace {

// Below this largest extent a model given in mm is almost surely in metres (a 2 mm "tool").
constexpr double kSuspiciouslySmallMm = 2.0;

struct AddMeshOptions {
  std::string file;
  std::string id;
  std::string units = "mm";
  std::string typology = "unclassified";
  std::string library;
  bool overwrite = false;
  std::string canonical_tip;  // empty: the file's frame is kept
};

// "+x" … "-z": the file's axis that points from the end held in the stand or chuck to the tip.
Eigen::Vector3d parse_axis_direction(const std::string& text) {
  if (text.size() == 2 && (text[0] == '+' || text[0] == '-') && text[1] >= 'x' && text[1] <= 'z') {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[text[1] - 'x'] = text[0] == '+' ? 1.0 : -1.0;
    return d;
  }
  throw Error(fmt::format("--canonical-frame {} is not an axis direction; give one of +x -x +y -y +z -z (the file's axis "
                          "from the held end towards the tip).",
                          text));
}

// Unused vertices carry no surface but would stretch the bounding box that the library records
// and that TTool's initial pose is centred on; dropping them changes nothing else.
std::size_t drop_unreferenced_vertices(TriangleMesh& mesh) {
  std::vector<int> new_index(mesh.vertices.size(), -1);
  for (const auto& face : mesh.faces) {
    for (int k = 0; k < 3; ++k) new_index[static_cast<std::size_t>(face[k])] = 0;
  }
  // The file's vertex order is kept, so the stored model lists vertices as the file did.
  std::vector<Eigen::Vector3d> kept;
  kept.reserve(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (new_index[i] < 0) continue;
    new_index[i] = static_cast<int>(kept.size());
    kept.push_back(mesh.vertices[i]);
  }
  const std::size_t dropped = mesh.vertices.size() - kept.size();
  if (dropped == 0) return 0;
  for (auto& face : mesh.faces) {
    for (int k = 0; k < 3; ++k) face[k] = new_index[static_cast<std::size_t>(face[k])];
  }
  mesh.vertices = std::move(kept);
  return dropped;
}

std::string yes_no(bool value) { return value ? "yes" : "NO"; }

void print_qa_table(const std::string& file, const mesh::MeshQADetails& d) {
  const MeshQA& qa = d.qa;
  const Eigen::Vector3d size = qa.bbox_max - qa.bbox_min;
  std::string t = fmt::format("mesh QA of {}\n", file);
  const auto row = [&t](const char* check, const std::string& result) { t += fmt::format("  {:<20}{}\n", check, result); };
  row("closed", fmt::format("{:<4}({} border edges)", yes_no(qa.closed), d.border_edges));
  row("manifold", fmt::format("{:<4}({} non-manifold edges, {} non-manifold vertices, {} degenerate faces)",
                              yes_no(qa.manifold), d.non_manifold_edges, d.non_manifold_vertices, d.degenerate_faces));
  row("consistent winding", fmt::format("{:<4}({} edges with both faces wound the same way)",
                                        yes_no(d.flipped_edges == 0), d.flipped_edges));
  row("self-intersections", qa.self_intersections ? "YES" : "none");
  row("outward", yes_no(qa.outward));
  row("volume", fmt::format("{:.3f} mm^3", qa.volume_mm3));
  row("area", fmt::format("{:.3f} mm^2", qa.area_mm2));
  row("bbox size", fmt::format("{:.3f} x {:.3f} x {:.3f} mm", size.x(), size.y(), size.z()));
  row("bbox min", fmt::format("{:.3f} {:.3f} {:.3f} mm", qa.bbox_min.x(), qa.bbox_min.y(), qa.bbox_min.z()));
  row("bbox max", fmt::format("{:.3f} {:.3f} {:.3f} mm", qa.bbox_max.x(), qa.bbox_max.y(), qa.bbox_max.z()));
  row("triangles", std::to_string(qa.triangles));
  row("vertices", std::to_string(qa.vertices));
  row("components", std::to_string(d.connected_components));
  row("QA", fmt::format("{} ({:.2f} s)", qa.passes() ? "PASS" : "FAIL", d.seconds));
  std::fputs(t.c_str(), stdout);
}

// What to do about the worst problem found: orientation alone is a quick fix in any editor;
// holes, non-manifold parts and self-intersections need a repair or a fresh watertight wrap.
std::string suggested_fix(const mesh::MeshQADetails& d) {
  const MeshQA& qa = d.qa;
  if (!qa.closed || !qa.manifold || qa.self_intersections) {
    return "close and repair it (e.g. MeshLab's Close Holes and Remove Non-Manifold Edges) or wrap it into a watertight "
           "mesh with `ttool mesh`";
  }
  if (d.flipped_edges > 0) return "re-orient its faces coherently (e.g. MeshLab's Re-Orient all faces coherently)";
  return "flip its normals so they point outward (e.g. Blender's Mesh > Normals > Flip)";
}

std::string joined(const std::vector<std::string>& parts) {
  std::string text;
  for (std::size_t i = 0; i < parts.size(); ++i) text += (i == 0 ? "" : i + 1 == parts.size() ? ", and " : ", ") + parts[i];
  return text;
}

int add_mesh(const AddMeshOptions& o) {
  validate_tool_id(o.id, "--id");
  validate_tool_id(o.typology, "--typology");
  const LengthUnit unit = parse_length_unit(o.units, "--units");
  const double scale = millimetres_per(unit);
  const std::filesystem::path file(o.file);
  std::optional<mesh::CanonicalFrameOptions> canonical;
  if (!o.canonical_tip.empty()) {
    // The frame the scan and the catalogue give a tool of this typology (docs/canonical-frame.md),
    // so that an imported model is posed, rendered and scored like the others.
    canonical.emplace();
    canonical->up = parse_axis_direction(o.canonical_tip);
    try {
      canonical->shape = mesh::tool_shape_of_id(o.typology + "_");
    } catch (const Error&) {
      throw Error(fmt::format("--canonical-frame needs a --typology whose frame is defined (docs/canonical-frame.md), not "
                              "`{}`: e.g. twist_drill_bit, circular_saw_blade or saber_saw_blade.",
                              o.typology));
    }
  }

  TriangleMesh mesh = read_mesh(file, scale);
  const std::size_t dropped = drop_unreferenced_vertices(mesh);
  if (dropped > 0) std::printf("dropped %zu %s that no face uses\n", dropped, dropped == 1 ? "vertex" : "vertices");

  const mesh::MeshQADetails details = mesh::compute_mesh_qa_details(mesh);
  print_qa_table(o.file, details);

  const Eigen::Vector3d size = details.qa.bbox_max - details.qa.bbox_min;
  if (unit == LengthUnit::mm && size.maxCoeff() < kSuspiciouslySmallMm) {
    std::fprintf(stderr, "warning: %s is only %.4f mm across; if the file is in metres, pass --units m.\n",
                 o.file.c_str(), size.maxCoeff());
  }
  if (!details.qa.passes()) {
    const std::string problems = joined(mesh::mesh_qa_problems(details));
    // The library only holds models that pass QA: the tracker and renderer rely on watertightness.
    throw Error(fmt::format("{} {}; {}.", o.file, problems, suggested_fix(details)));
  }

  ToolEntry entry;
  std::optional<mesh::CanonicalFrame> frame;
  if (canonical) {
    frame = mesh::canonical_frame(mesh, *canonical);
    mesh = mesh::transformed_mesh(mesh, frame->canonical_from_input);
    entry.nominal_dimensions_mm = {{"length", frame->length_mm}, {"diameter", frame->diameter_mm}};
    std::printf("canonical frame: %s; length %.2f mm, diameter %.2f mm\n", frame->convention.c_str(), frame->length_mm,
                frame->diameter_mm);
  }
  entry.id = o.id;
  entry.typology = o.typology;
  entry.source = ToolSource::imported;
  entry.scale.factor = scale;
  entry.scale.relative_uncertainty = 0.0;  // the file's own unit is taken at its word
  entry.scale.method = "file_units";
  entry.provenance = {{"file", file.filename().string()},
                      {"file_sha256", sha256_file_hex(file)},
                      {"units", std::string(to_string(unit))},
                      {"dropped_unreferenced_vertices", dropped},
                      {"qa_border_edges", details.border_edges},
                      {"qa_non_manifold_edges", details.non_manifold_edges},
                      {"qa_non_manifold_vertices", details.non_manifold_vertices},
                      {"qa_connected_components", details.connected_components}};
  entry.qa = frame ? mesh::compute_mesh_qa(mesh) : details.qa;  // the bounding box moved with the frame
  if (frame) {
    const Eigen::Matrix4d T = frame->canonical_from_input.matrix();
    std::vector<double> row_major;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) row_major.push_back(T(r, c));
    }
    entry.provenance["canonical_frame"] = {{"tip_direction_in_file", o.canonical_tip},
                                           {"convention", frame->convention},
                                           {"canonical_from_file_mm", row_major}};
  }

  ToolLibrary library = ToolLibrary::create_or_open(o.library);
  const ToolEntry stored = library.add(entry, mesh, o.overwrite);
  std::printf("added %s (%s, %zu triangles, %.1f mm^3) to %s\n", stored.id.c_str(), stored.typology.c_str(),
              stored.qa.triangles, stored.qa.volume_mm3, o.library.c_str());
  return 0;
}

}  // namespace

void register_library_import_commands(CLI::App& library) {
  CLI::App* command = library.add_subcommand(
      "add-mesh", "Add an OBJ, PLY or STL mesh as a tool: scaled to mm, QA-checked (closed, manifold, outward)");
  auto o = std::make_shared<AddMeshOptions>();
  command->add_option("file", o->file, "The mesh file (.obj, .ply or .stl)")->required();
  command->add_option("--id", o->id, "Tool id: a-z, 0-9 and _, e.g. ycb_power_drill")->required();
  command->add_option("--units", o->units, "Length unit of the file: mm or m")->capture_default_str();
  command->add_option("--typology", o->typology, "Tool typology, e.g. auger_drill_bit")->capture_default_str();
  command->add_option("--library", o->library, "Library folder (created when missing)")->required();
  command->add_flag("--overwrite", o->overwrite, "Replace a tool with the same id");
  command->add_option("--canonical-frame", o->canonical_tip,
                      "Move the model into its typology's frame (docs/canonical-frame.md); the value is the file's axis "
                      "from the held end to the tip: +x -x +y -y +z -z");
  command->footer(
      "Examples:\n"
      "  ttool library add-mesh textured_simple_reoriented.obj --id ycb_power_drill --units m --library lib\n"
      "  ttool library add-mesh scissors.obj --id saber_saw_blade_scissors --typology saber_saw_blade --units m \\\n"
      "      --canonical-frame +x --library lib   (posed like a scanned or catalogue blade)\n");
  on_run(command, [o] { return add_mesh(*o); });
}

}  // namespace ttool::cli
