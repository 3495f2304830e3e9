// All of the wrap's CGAL code is in this one translation unit (CGAL TUs are slow to compile).
// Pipeline and measured figures: docs/wrap.md.
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_filter.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <CGAL/alpha_wrap_3.h>
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

#include "ttool/core/error.hpp"
#include "ttool/mesh/wrap.hpp"

namespace ttool::mesh {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using VertexIndex = SurfaceMesh::Vertex_index;
using Polygon = std::array<std::size_t, 3>;
namespace PMP = CGAL::Polygon_mesh_processing;
namespace SMS = CGAL::Surface_mesh_simplification;

using SearchTraits = CGAL::Search_traits_3<Kernel>;
using NeighborSearch = CGAL::Orthogonal_k_neighbor_search<SearchTraits>;
using KdTree = NeighborSearch::Tree;

using Triangles = std::vector<Kernel::Triangle_3>;
using TrianglePrimitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using TriangleTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, TrianglePrimitive>>;

constexpr unsigned kSpacingNeighbours = 6;
constexpr unsigned kPlaneNeighbours = 16;
constexpr double kAlphaPerPointSpacing = 2.5;
constexpr double kAlphaPerSoupEdge = 2.0;
constexpr double kMaxAlphaPerDiagonal = 1.0 / 50.0;
constexpr double kOffsetPerAlpha = 1.0 / 30.0;
// A vertex never moves by more than this many offsets: where the wrap bridges a concavity
// narrower than 2 alpha, it is legitimately far from the input and must stay where it is.
constexpr double kMaxCompensationPerOffset = 2.0;
constexpr double kSharpEdgeDegrees = 60.0;
constexpr int kRemeshIterations = 3;

Point to_point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Vector3d to_eigen(const Point& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Vector3d to_eigen(const Vector& v) { return {v.x(), v.y(), v.z()}; }

double bbox_diagonal(const std::vector<Point>& points) {
  const auto box = CGAL::bbox_3(points.begin(), points.end());
  const double dx = box.xmax() - box.xmin(), dy = box.ymax() - box.ymin(), dz = box.zmax() - box.zmin();
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// The local surface the wrap should lie on: its point under the query and its unit normal there.
struct LocalPlane {
  Eigen::Vector3d centre;
  Eigen::Vector3d normal;
  double distance_to_input;  // from the query to the input: its closest triangle, or the points' local quadric
};

// Where the input surface is near a query point. Points: the least-squares plane of the nearest
// samples, which lies on the sampled surface rather than on one sample (moving onto the closest
// sample would overshoot by up to half the spacing). Soups: the closest triangle's plane.
class InputSurface {
 public:
  explicit InputSurface(const std::vector<Point>& points) : points_(&points) {
    kd_tree_ = std::make_unique<KdTree>(points.begin(), points.end());
    kd_tree_->build();
  }
  InputSurface(const std::vector<Point>& points, const std::vector<Polygon>& polygons) {
    triangles_.reserve(polygons.size());
    for (const auto& f : polygons) {
      Kernel::Triangle_3 t(points[f[0]], points[f[1]], points[f[2]]);
      if (!t.is_degenerate()) triangles_.push_back(t);
    }
    triangle_tree_ = std::make_unique<TriangleTree>(triangles_.cbegin(), triangles_.cend());
    triangle_tree_->accelerate_distance_queries();
  }

  LocalPlane near(const Point& query) const {
    if (triangle_tree_) {
      const auto [closest, primitive] = triangle_tree_->closest_point_and_primitive(query);
      Eigen::Vector3d normal = to_eigen(primitive->supporting_plane().orthogonal_vector());
      normal.normalize();
      return {to_eigen(closest), normal, std::sqrt(CGAL::squared_distance(query, closest))};
    }
    NeighborSearch search(*kd_tree_, query, kPlaneNeighbours);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> near_points;
    for (const auto& hit : search) {
      near_points.push_back(to_eigen(hit.first));
      mean += near_points.back();
    }
    mean /= static_cast<double>(near_points.size());
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (const auto& p : near_points) covariance += (p - mean) * (p - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
    const Eigen::Vector3d normal = solver.eigenvectors().col(0);  // eigenvalues ascend: col 0 is the normal
    const Eigen::Vector3d e1 = solver.eigenvectors().col(2), e2 = solver.eigenvectors().col(1);
    // The plane through the neighbours' mean lies inside a convex surface by about r^2 / 4R (a
    // hundredth of a mm for 0.5 mm neighbourhoods on R = 6 mm), so a quadratic height field over
    // it gives the surface point under the query instead.
    Eigen::MatrixXd A(near_points.size(), 6);
    Eigen::VectorXd h(near_points.size());
    for (std::size_t i = 0; i < near_points.size(); ++i) {
      const Eigen::Vector3d d = near_points[i] - mean;
      const double x = d.dot(e1), y = d.dot(e2);
      A.row(static_cast<Eigen::Index>(i)) << 1.0, x, y, x * x, x * y, y * y;
      h[static_cast<Eigen::Index>(i)] = d.dot(normal);
    }
    const Eigen::VectorXd c = A.colPivHouseholderQr().solve(h);
    const Eigen::Vector3d q = to_eigen(query) - mean;
    const double x = q.dot(e1), y = q.dot(e2);
    double height = c[0] + c[1] * x + c[2] * y + c[3] * x * x + c[4] * x * y + c[5] * y * y;
    if (!std::isfinite(height)) height = 0.0;
    const Eigen::Vector3d on_surface = mean + x * e1 + y * e2 + height * normal;
    const Eigen::Vector3d slope_normal = (normal - (c[1] + 2.0 * c[3] * x + c[4] * y) * e1 - (c[2] + c[4] * x + 2.0 * c[5] * y) * e2).normalized();
    const Eigen::Vector3d surface_normal = slope_normal.allFinite() ? slope_normal : normal;
    return {on_surface, surface_normal, std::abs((to_eigen(query) - on_surface).dot(surface_normal))};
  }

  // Mean distance from each input point to its nearest neighbours: the sampling density.
  double mean_spacing() const {
    double sum = 0.0;
    std::size_t count = 0;
    for (const auto& p : *points_) {
      NeighborSearch search(*kd_tree_, p, kSpacingNeighbours + 1);  // the first hit is p itself
      for (const auto& [q, squared] : search) {
        if (squared > 0.0) {
          sum += std::sqrt(squared);
          ++count;
        }
      }
    }
    return count > 0 ? sum / static_cast<double>(count) : 0.0;
  }

 private:
  const std::vector<Point>* points_ = nullptr;
  std::unique_ptr<KdTree> kd_tree_;
  Triangles triangles_;
  std::unique_ptr<TriangleTree> triangle_tree_;
};

double median_edge_length(const std::vector<Point>& points, const std::vector<Polygon>& polygons) {
  std::vector<double> lengths;
  lengths.reserve(polygons.size() * 3);
  for (const auto& f : polygons) {
    for (int k = 0; k < 3; ++k) {
      const double l = std::sqrt(CGAL::squared_distance(points[f[k]], points[f[(k + 1) % 3]]));
      if (l > 0.0) lengths.push_back(l);
    }
  }
  if (lengths.empty()) return 0.0;
  std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
  return lengths[lengths.size() / 2];
}

TriangleMesh to_triangle_mesh(SurfaceMesh sm) {
  sm.collect_garbage();
  TriangleMesh mesh;
  mesh.vertices.reserve(sm.number_of_vertices());
  for (const auto v : sm.vertices()) mesh.vertices.push_back(to_eigen(sm.point(v)));
  mesh.faces.reserve(sm.number_of_faces());
  for (const auto f : sm.faces()) {
    Eigen::Vector3i face;
    int k = 0;
    for (const auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) face[k++] = static_cast<int>(v);
    mesh.faces.push_back(face);
  }
  return mesh;
}

// Keeps the largest component: the wrap also closes around outlier clusters the isolation left.
std::size_t drop_small_components(SurfaceMesh& sm) {
  auto component_of = sm.add_property_map<SurfaceMesh::Face_index, std::size_t>("f:wrap_component", 0).first;
  const std::size_t components = PMP::connected_components(sm, component_of);
  sm.remove_property_map(component_of);
  if (components <= 1) return 0;
  PMP::keep_largest_connected_components(sm, 1);
  sm.collect_garbage();
  return components - 1;
}

void remesh(SurfaceMesh& sm, double target_edge) {
  auto sharp = sm.add_property_map<SurfaceMesh::Edge_index, bool>("e:wrap_sharp", false).first;
  PMP::detect_sharp_edges(sm, kSharpEdgeDegrees, sharp);
  PMP::isotropic_remeshing(faces(sm), target_edge, sm,
                           CGAL::parameters::number_of_iterations(kRemeshIterations)
                               .edge_is_constrained_map(sharp)
                               .protect_constraints(false));
  sm.remove_property_map(sharp);
  sm.collect_garbage();
}

void decimate(SurfaceMesh& sm, std::size_t max_triangles) {
  if (sm.number_of_faces() <= max_triangles) return;
  // On a closed triangle mesh E = 3F/2; Count_stop_predicate counts edges in CGAL 5.5.
  SMS::Count_stop_predicate<SurfaceMesh> stop(max_triangles * 3 / 2);
  SMS::edge_collapse(sm, stop, CGAL::parameters::filter(SMS::Bounded_normal_change_filter<>()));
  sm.collect_garbage();
}

double mesh_area(const SurfaceMesh& sm) { return PMP::area(sm); }

// Moves every vertex along its normal onto the input's local plane, at most
// kMaxCompensationPerOffset offsets. A move that would turn one of the vertex's faces by more
// than 60 degrees is not made (at a sharp rim the rounded wrap would fold onto the edge), and
// vertices of faces that end up crossing others go back where they were.
void compensate_offset(SurfaceMesh& sm, const InputSurface& input, double offset) {
  auto normals = sm.add_property_map<VertexIndex, Vector>("v:wrap_normal", Vector(0, 0, 0)).first;
  PMP::compute_vertex_normals(sm, normals);
  const double max_move = kMaxCompensationPerOffset * offset;
  std::vector<Point> original(sm.number_of_vertices()), moved(sm.number_of_vertices());
  for (const auto v : sm.vertices()) {
    const Eigen::Vector3d p = to_eigen(sm.point(v));
    const Eigen::Vector3d n = to_eigen(normals[v]);
    const LocalPlane plane = input.near(sm.point(v));
    const double along = n.dot(plane.normal);
    double move = offset;  // fall back to the nominal offset where the plane is edge-on
    if (std::abs(along) > 0.5) move = (p - plane.centre).dot(plane.normal) / along;
    // The wrap lies outside the input by construction, so a move outward is a bad fit (a rim).
    move = std::clamp(move, 0.0, max_move);
    original[static_cast<std::size_t>(v)] = sm.point(v);
    moved[static_cast<std::size_t>(v)] = to_point(p - move * n);
  }
  sm.remove_property_map(normals);
  auto face_normal = [&sm](SurfaceMesh::Face_index f, const std::vector<Point>& at) {
    std::array<Eigen::Vector3d, 3> c;
    int k = 0;
    for (const auto u : CGAL::vertices_around_face(sm.halfedge(f), sm)) c[k++] = to_eigen(at[static_cast<std::size_t>(u)]);
    return Eigen::Vector3d((c[1] - c[0]).cross(c[2] - c[0]));
  };
  std::vector<Point> result = original;
  for (const auto v : sm.vertices()) {
    bool keeps_faces = true;
    for (const auto f : CGAL::faces_around_target(sm.halfedge(v), sm)) {
      if (f == SurfaceMesh::null_face()) continue;
      const Eigen::Vector3d before = face_normal(f, original), after = face_normal(f, moved);
      if (before.dot(after) < 0.5 * before.norm() * after.norm()) keeps_faces = false;
    }
    if (keeps_faces) result[static_cast<std::size_t>(v)] = moved[static_cast<std::size_t>(v)];
  }
  for (const auto v : sm.vertices()) sm.point(v) = result[static_cast<std::size_t>(v)];
  for (int round = 0; round < 5; ++round) {
    std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> pairs;
    PMP::self_intersections<CGAL::Sequential_tag>(sm, std::back_inserter(pairs));
    if (pairs.empty()) break;
    for (const auto& [f, g] : pairs) {
      for (const auto face : {f, g}) {
        for (const auto u : CGAL::vertices_around_face(sm.halfedge(face), sm)) sm.point(u) = original[static_cast<std::size_t>(u)];
      }
    }
  }
}

double mean_distance_to_input(const SurfaceMesh& sm, const InputSurface& input) {
  double sum = 0.0;
  for (const auto v : sm.vertices()) sum += input.near(sm.point(v)).distance_to_input;
  return sm.number_of_vertices() > 0 ? sum / static_cast<double>(sm.number_of_vertices()) : 0.0;
}

bool intersects_itself(const SurfaceMesh& sm) { return PMP::does_self_intersect<CGAL::Sequential_tag>(sm); }

struct WrapInput {
  std::vector<Point> points;
  std::vector<Polygon> polygons;  // empty for a point set
};

void check_options(const WrapOptions& o) {
  auto bad = [](double v) { return !std::isfinite(v) || v < 0.0; };
  if (bad(o.alpha_mm)) throw Error(fmt::format("wrap: alpha_mm is {}; give a positive size in mm, or 0 for automatic.", o.alpha_mm));
  if (bad(o.offset_mm)) throw Error(fmt::format("wrap: offset_mm is {}; give a positive size in mm, or 0 for automatic.", o.offset_mm));
  if (bad(o.target_edge_mm)) {
    throw Error(fmt::format("wrap: target_edge_mm is {}; give a positive length in mm, or 0 for automatic.", o.target_edge_mm));
  }
  if (o.max_triangles < 100) {
    throw Error(fmt::format("wrap: max_triangles is {}; a tool model needs a budget of at least 100 triangles.", o.max_triangles));
  }
}

TriangleMesh run_wrap(const WrapInput& in, const WrapOptions& options, WrapReport* report_out) {
  const auto start = std::chrono::steady_clock::now();
  check_options(options);
  WrapReport report;
  const bool is_soup = !in.polygons.empty();
  const InputSurface input = is_soup ? InputSurface(in.points, in.polygons) : InputSurface(in.points);
  const double diagonal = bbox_diagonal(in.points);
  if (!(diagonal > 0.0)) throw Error("wrap: the input points all coincide; give a point set or mesh that spans a volume.");

  report.input_spacing_mm = is_soup ? median_edge_length(in.points, in.polygons) : input.mean_spacing();
  // Points need alpha well above their spacing, or the ball slips between them into the solid.
  const double automatic_alpha = is_soup ? std::min(kAlphaPerSoupEdge * report.input_spacing_mm, kMaxAlphaPerDiagonal * diagonal)
                                         : kAlphaPerPointSpacing * report.input_spacing_mm;
  report.alpha_mm = options.alpha_mm > 0.0 ? options.alpha_mm : automatic_alpha;
  report.offset_mm = options.offset_mm > 0.0 ? options.offset_mm : kOffsetPerAlpha * report.alpha_mm;
  if (!(report.alpha_mm > 0.0)) throw Error("wrap: the input has no spacing to derive alpha from; set alpha_mm explicitly.");

  SurfaceMesh sm;
  if (is_soup) {
    CGAL::alpha_wrap_3(in.points, in.polygons, report.alpha_mm, report.offset_mm, sm);
  } else {
    CGAL::alpha_wrap_3(in.points, report.alpha_mm, report.offset_mm, sm);
  }
  report.triangles_wrapped = sm.number_of_faces();
  if (sm.is_empty()) {
    throw Error(fmt::format("wrap: the alpha wrap with alpha {:.3f} mm came out empty; give a larger alpha_mm.", report.alpha_mm));
  }
  if (const std::size_t dropped = drop_small_components(sm); dropped > 0) {
    report.problems.push_back(fmt::format("dropped {} small component(s) the wrap closed around outliers", dropped));
  }

  const double budget_edge = std::sqrt(mesh_area(sm) / (2.0 * static_cast<double>(options.max_triangles) * std::sqrt(3.0) / 4.0));
  const double target_edge = options.target_edge_mm > 0.0 ? options.target_edge_mm : std::max(0.5 * report.alpha_mm, budget_edge);
  SurfaceMesh remeshed = sm;
  remesh(remeshed, target_edge);
  SurfaceMesh result = remeshed;
  decimate(result, options.max_triangles);
  if (intersects_itself(result) || result.number_of_faces() > options.max_triangles) {
    // Edge collapses can fold the surface in thin parts; remeshing alone to the budget does not.
    report.problems.push_back("decimation made the surface intersect itself: remeshed to the budget instead");
    result = sm;
    remesh(result, std::sqrt(mesh_area(sm) / (0.8 * static_cast<double>(options.max_triangles) * std::sqrt(3.0) / 4.0)));
    if (intersects_itself(result)) {
      // Remeshing can fold thin parts too. The wrap itself is free of self-intersections by
      // construction, so decimate it alone, and keep it whole (over the budget) if that folds.
      report.problems.push_back("remeshing to the budget made the surface intersect itself: decimated the wrap instead");
      result = sm;
      decimate(result, options.max_triangles);
      if (intersects_itself(result)) {
        report.problems.push_back("decimating the wrap made it intersect itself: kept the wrap over the budget");
        result = sm;
      }
    }
  }

  if (options.compensate_offset) {
    SurfaceMesh compensated = result;
    compensate_offset(compensated, input, report.offset_mm);
    report.mean_offset_after_mm = mean_distance_to_input(compensated, input);
    if (intersects_itself(compensated)) {
      report.problems.push_back("offset compensation made the surface intersect itself: kept the uncompensated wrap");
      report.mean_offset_after_mm = mean_distance_to_input(result, input);
    } else {
      result = std::move(compensated);
      report.offset_compensated = true;
    }
  } else {
    report.mean_offset_after_mm = mean_distance_to_input(result, input);
  }
  if (!PMP::is_outward_oriented(result)) PMP::reverse_face_orientations(result);

  TriangleMesh mesh = to_triangle_mesh(std::move(result));
  report.triangles_final = mesh.faces.size();
  report.qa = compute_mesh_qa_details(mesh);
  const auto qa_problems = mesh_qa_problems(report.qa);
  report.problems.insert(report.problems.end(), qa_problems.begin(), qa_problems.end());
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (report_out) *report_out = report;
  if (!report.qa.qa.passes()) {
    std::string steps;
    for (const auto& p : report.problems) steps += (steps.empty() ? "" : "; ") + p;
    throw Error(fmt::format("wrap: the wrapped mesh {} even after repair ({}); try a larger alpha_mm than {:.3f} mm.",
                            qa_problems.empty() ? "fails QA" : qa_problems.front(), steps, report.alpha_mm));
  }
  return mesh;
}

void check_finite(const Eigen::Vector3d& p, std::size_t index, const char* what) {
  if (!p.allFinite()) {
    throw Error(fmt::format("wrap: {} {} has a non-finite coordinate; remove it from the input.", what, index));
  }
}

}  // namespace

TriangleMesh wrap_watertight(const std::vector<Eigen::Vector3d>& points, const WrapOptions& options, WrapReport* report) {
  if (points.size() < 4) {
    throw Error(fmt::format("wrap: {} input points are too few to wrap; give at least 4 (in practice thousands).", points.size()));
  }
  WrapInput in;
  in.points.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    check_finite(points[i], i, "point");
    in.points.push_back(to_point(points[i]));
  }
  return run_wrap(in, options, report);
}

TriangleMesh wrap_watertight(const TriangleMesh& soup, const WrapOptions& options, WrapReport* report) {
  WrapInput in;
  in.points.reserve(soup.vertices.size());
  for (std::size_t i = 0; i < soup.vertices.size(); ++i) {
    check_finite(soup.vertices[i], i, "vertex");
    in.points.push_back(to_point(soup.vertices[i]));
  }
  const auto n = static_cast<long long>(soup.vertices.size());
  for (std::size_t f = 0; f < soup.faces.size(); ++f) {
    const auto& face = soup.faces[f];
    if ((face.array() < 0).any() || (face.cast<long long>().array() >= n).any()) {
      throw Error(fmt::format("wrap: face {} refers to a vertex outside the {} vertices of the mesh; fix the file that "
                              "produced it.",
                              f, n));
    }
    if (face[0] == face[1] || face[1] == face[2] || face[0] == face[2]) continue;
    in.polygons.push_back({static_cast<std::size_t>(face[0]), static_cast<std::size_t>(face[1]),
                           static_cast<std::size_t>(face[2])});
  }
  if (in.polygons.empty()) throw Error("wrap: the mesh has no non-degenerate faces; give a mesh with triangles, or its points.");
  return run_wrap(in, options, report);
}

}  // namespace ttool::mesh
