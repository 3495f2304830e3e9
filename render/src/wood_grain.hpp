#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ttool/render/material.hpp"

namespace ttool::render {

// The colour of procedural timber at a model-frame point (see WoodGrain).
class WoodPattern {
 public:
  explicit WoodPattern(const WoodGrain& grain);
  Rgb colour(const Eigen::Vector3f& p_model) const;

 private:
  WoodGrain grain_;
  Eigen::Vector3f pith_;
  Eigen::Vector3f along_;
  Eigen::Vector3f across_1_;
  Eigen::Vector3f across_2_;
};

}  // namespace ttool::render
