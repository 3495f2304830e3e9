#include "materials.hpp"

namespace ttool::render {
namespace {

class EmitterBsdf final : public Bsdf {
 public:
  explicit EmitterBsdf(const Emitter& desc) : desc_(desc) {}
  Rgb eval(const SurfaceProperties&, const Eigen::Vector3f&, const Eigen::Vector3f&) const override {
    return Rgb::Zero();
  }
  float pdf(const SurfaceProperties&, const Eigen::Vector3f&, const Eigen::Vector3f&) const override { return 0.0f; }
  std::optional<BsdfSample> sample(const SurfaceProperties&, const Eigen::Vector3f&,
                                   const Eigen::Vector3f&) const override {
    return std::nullopt;
  }
  const Emitter* emitter() const override { return &desc_; }

 private:
  Emitter desc_;
};

}  // namespace

std::unique_ptr<Bsdf> make_emitter_bsdf(const Emitter& desc) { return std::make_unique<EmitterBsdf>(desc); }

}  // namespace ttool::render
