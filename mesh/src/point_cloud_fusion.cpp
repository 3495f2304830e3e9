#include "ttool/mesh/point_cloud_fusion.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <unordered_map>

#include "point_grid.hpp"
#include "ttool/core/error.hpp"

namespace ttool::mesh {

namespace {

struct Property {
  std::string name;
  std::string type;
  std::string count_type;  // non-empty for a list property
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

std::size_t type_size(const std::string& type, const std::filesystem::path& file) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" || type == "float32") return 4;
  if (type == "double" || type == "float64") return 8;
  throw Error(fmt::format("{}: unknown PLY property type '{}'; write the cloud with standard PLY types (float, double, uchar…).",
                          file.string(), type));
}

double read_binary(const char* p, const std::string& type) {
  const auto as = [p](auto value) {
    std::memcpy(&value, p, sizeof(value));
    return static_cast<double>(value);
  };
  if (type == "char" || type == "int8") return as(std::int8_t{});
  if (type == "uchar" || type == "uint8") return as(std::uint8_t{});
  if (type == "short" || type == "int16") return as(std::int16_t{});
  if (type == "ushort" || type == "uint16") return as(std::uint16_t{});
  if (type == "int" || type == "int32") return as(std::int32_t{});
  if (type == "uint" || type == "uint32") return as(std::uint32_t{});
  if (type == "float" || type == "float32") return as(float{});
  return as(double{});
}

[[noreturn]] void truncated(const std::filesystem::path& file, const std::string& element) {
  throw Error(fmt::format("{}: the PLY body ends inside element '{}'; the file is truncated, write it again.", file.string(), element));
}

int property_index(const Element& e, const std::string& name) {
  for (std::size_t i = 0; i < e.properties.size(); ++i) {
    if (e.properties[i].name == name && e.properties[i].count_type.empty()) return static_cast<int>(i);
  }
  return -1;
}

bool in_region(const OccupancyGrid& region, const Eigen::Vector3d& p, int reach) {
  const Eigen::Vector3i c = region.cell_of(p);
  for (int dz = -reach; dz <= reach; ++dz)
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx) {
        if (region.at(c.x() + dx, c.y() + dy, c.z() + dz)) return true;
      }
  return false;
}

}  // namespace

PointCloud read_point_cloud_ply(const std::filesystem::path& file, double unit_scale) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot open the point cloud; check the path given for the dense cloud.", file.string()));
  std::string line;
  std::getline(in, line);
  if (line.rfind("ply", 0) != 0) {
    throw Error(fmt::format("{}: not a PLY file (it does not start with 'ply'); give a .ply point cloud.", file.string()));
  }
  bool ascii = false;
  std::vector<Element> elements;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "format") {
      std::string format;
      words >> format;
      if (format == "ascii") ascii = true;
      else if (format != "binary_little_endian") {
        throw Error(fmt::format("{}: PLY format '{}' is not supported; convert the cloud to ascii or binary_little_endian.",
                                file.string(), format));
      }
    } else if (word == "element") {
      Element e;
      words >> e.name >> e.count;
      elements.push_back(e);
    } else if (word == "property" && !elements.empty()) {
      Property p;
      words >> p.type;
      if (p.type == "list") words >> p.count_type >> p.type;
      words >> p.name;
      elements.back().properties.push_back(p);
    } else if (word == "end_header") {
      break;
    }
  }
  if (!in) throw Error(fmt::format("{}: the PLY header has no end_header line; the file is damaged.", file.string()));

  PointCloud cloud;
  for (const Element& e : elements) {
    const bool is_vertex = e.name == "vertex";
    const int ix = property_index(e, "x"), iy = property_index(e, "y"), iz = property_index(e, "z");
    const int inx = property_index(e, "nx"), iny = property_index(e, "ny"), inz = property_index(e, "nz");
    if (is_vertex && (ix < 0 || iy < 0 || iz < 0)) {
      throw Error(fmt::format("{}: the PLY vertex element has no x, y, z properties; give a point cloud with coordinates.", file.string()));
    }
    const bool has_normals = is_vertex && inx >= 0 && iny >= 0 && inz >= 0;
    std::vector<double> values(e.properties.size());
    for (std::size_t n = 0; n < e.count; ++n) {
      if (ascii) {
        if (!std::getline(in, line)) truncated(file, e.name);
        std::istringstream words(line);
        for (std::size_t p = 0; p < e.properties.size(); ++p) {
          if (!e.properties[p].count_type.empty()) {
            double count = 0;
            words >> count;
            for (int c = 0; c < static_cast<int>(count); ++c) words >> values[p];
          } else {
            words >> values[p];
          }
        }
        if (words.fail()) truncated(file, e.name);
      } else {
        char buffer[8];
        for (std::size_t p = 0; p < e.properties.size(); ++p) {
          const Property& property = e.properties[p];
          if (!property.count_type.empty()) {
            const std::size_t size = type_size(property.count_type, file);
            if (!in.read(buffer, static_cast<std::streamsize>(size))) truncated(file, e.name);
            const auto count = static_cast<std::size_t>(read_binary(buffer, property.count_type));
            in.ignore(static_cast<std::streamsize>(count * type_size(property.type, file)));
            if (!in) truncated(file, e.name);
          } else {
            const std::size_t size = type_size(property.type, file);
            if (!in.read(buffer, static_cast<std::streamsize>(size))) truncated(file, e.name);
            values[p] = read_binary(buffer, property.type);
          }
        }
      }
      if (!is_vertex) continue;
      const Eigen::Vector3d point(values[static_cast<std::size_t>(ix)], values[static_cast<std::size_t>(iy)],
                                  values[static_cast<std::size_t>(iz)]);
      if (!point.allFinite()) continue;
      cloud.points.push_back(unit_scale * point);
      if (has_normals) {
        const Eigen::Vector3d normal(values[static_cast<std::size_t>(inx)], values[static_cast<std::size_t>(iny)],
                                     values[static_cast<std::size_t>(inz)]);
        cloud.normals.push_back(normal.norm() > 0.0 && normal.allFinite() ? Eigen::Vector3d(normal.normalized())
                                                                          : Eigen::Vector3d::Zero());
      }
    }
  }
  return cloud;
}

IsolatedTool fuse_point_cloud(const IsolatedTool& tool, const PointCloud& cloud, const FusionOptions& options, FusionStats* stats) {
  if (!cloud.normals.empty() && cloud.normals.size() != cloud.points.size()) {
    throw Error(fmt::format("fuse_point_cloud: the cloud has {} points but {} normals; give one normal per point or none.",
                            cloud.points.size(), cloud.normals.size()));
  }
  if (tool.region.occupied.empty()) {
    throw Error("fuse_point_cloud: the isolated tool has no region; isolate the carved hull with isolate_tool_head first.");
  }
  FusionStats local;
  local.cloud_points = cloud.points.size();
  IsolatedTool fused = tool;
  const Eigen::Vector3d& up = tool.up;
  const int reach = std::max(0, static_cast<int>(std::ceil(options.max_outside_mm / tool.region.cell_mm)));

  std::vector<Eigen::Vector3d> kept;
  std::vector<std::size_t> source;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const Eigen::Vector3d p = options.world_from_cloud * cloud.points[i];
    if (tool.stand_found && p.dot(up) < tool.stand_top_height_mm) continue;
    if (!in_region(tool.region, p, reach)) continue;
    kept.push_back(p);
    source.push_back(i);
  }

  // Missing normals: the cloud's local plane, turned to agree with the nearest hull normal.
  const PointGrid cloud_grid(kept, options.normal_radius_mm);
  const PointGrid hull_grid(tool.points, 2.0 * tool.region.cell_mm);
  for (std::size_t k = 0; k < kept.size(); ++k) {
    Eigen::Vector3d normal = cloud.normals.empty() ? Eigen::Vector3d::Zero()
                                                   : Eigen::Vector3d(options.world_from_cloud.linear() * cloud.normals[source[k]]);
    if (normal.isZero()) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      std::vector<std::size_t> near;
      cloud_grid.for_each_near(kept[k], options.normal_radius_mm, [&](std::size_t j) { near.push_back(j); });
      for (const std::size_t j : near) mean += kept[j];
      mean /= static_cast<double>(near.size());
      Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
      for (const std::size_t j : near) covariance += (kept[j] - mean) * (kept[j] - mean).transpose();
      if (near.size() >= 3) {
        normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvectors().col(0);
        ++local.normals_estimated;
      }
    }
    double best = 1e300;
    Eigen::Vector3d reference = Eigen::Vector3d::Zero();
    hull_grid.for_each_near(kept[k], 4.0 * tool.region.cell_mm, [&](std::size_t j) {
      const double d = (tool.points[j] - kept[k]).squaredNorm();
      if (d < best) {
        best = d;
        reference = tool.normals[j];
      }
    });
    if (!reference.isZero() && normal.dot(reference) < 0.0) normal = -normal;
    if (normal.isZero()) normal = reference;
    if (normal.isZero()) continue;  // an isolated point with no neighbours and no hull nearby
    fused.points.push_back(kept[k]);
    fused.normals.push_back(normal.normalized());
    ++local.kept;
  }
  if (stats) *stats = local;
  return fused;
}

}  // namespace ttool::mesh
