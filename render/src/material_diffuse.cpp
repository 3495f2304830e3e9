#include <cmath>
#include <optional>

#include "coated_lobe.hpp"
#include "materials.hpp"
#include "ttool/core/error.hpp"
#include "ttool/render/image.hpp"
#include "wood_grain.hpp"

namespace ttool::render {
namespace {

// Lambertian base coloured by a constant, a planar-projected texture or procedural wood, under
// an optional dielectric GGX coat.
class DiffuseBsdf final : public Bsdf {
 public:
  explicit DiffuseBsdf(const Diffuse& desc) : albedo_(desc.albedo), lobe_(desc.specular, desc.roughness) {
    if (desc.wood) {
      wood_.emplace(*desc.wood);
    } else if (!desc.texture.path.empty()) {
      if (desc.texture.u_axis_mm.norm() < 1e-9 || desc.texture.v_axis_mm.norm() < 1e-9) {
        throw Error("texture map " + desc.texture.path.string() +
                    " has a zero-length u_axis_mm or v_axis_mm; give each axis the tile size in mm.");
      }
      texture_ = load_image(desc.texture.path);
      origin_ = desc.texture.origin_mm.cast<float>();
      u_axis_ = (desc.texture.u_axis_mm / desc.texture.u_axis_mm.squaredNorm()).cast<float>();
      v_axis_ = (desc.texture.v_axis_mm / desc.texture.v_axis_mm.squaredNorm()).cast<float>();
    }
  }

  SurfaceProperties at(const SurfacePoint& point) const override {
    SurfaceProperties props;
    if (wood_) {
      props.albedo = wood_->colour(point.position_model);
    } else if (texture_) {
      const Eigen::Vector3f d = point.position_model - origin_;
      props.albedo = texture_->bilinear_tiled(d.dot(u_axis_), d.dot(v_axis_));
    } else {
      props.albedo = albedo_;
    }
    return props;
  }

  Rgb eval(const SurfaceProperties& props, const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const override {
    return lobe_.eval(props.albedo, wo, wi);
  }
  float pdf(const SurfaceProperties& props, const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const override {
    return lobe_.pdf(props.albedo, wo, wi);
  }
  std::optional<BsdfSample> sample(const SurfaceProperties& props, const Eigen::Vector3f& wo,
                                   const Eigen::Vector3f& u) const override {
    return lobe_.sample(props.albedo, wo, u);
  }

 private:
  Rgb albedo_;
  CoatedLobe lobe_;
  std::optional<WoodPattern> wood_;
  std::shared_ptr<const Image> texture_;
  Eigen::Vector3f origin_ = Eigen::Vector3f::Zero();
  Eigen::Vector3f u_axis_ = Eigen::Vector3f::Zero();
  Eigen::Vector3f v_axis_ = Eigen::Vector3f::Zero();
};

}  // namespace

std::unique_ptr<Bsdf> make_diffuse_bsdf(const Diffuse& desc) { return std::make_unique<DiffuseBsdf>(desc); }

}  // namespace ttool::render
