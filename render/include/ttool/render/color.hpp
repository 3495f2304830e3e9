#pragma once
#include <Eigen/Core>

namespace ttool::render {

// Linear RGB radiance or reflectance, in the Rec. 709 / sRGB primaries.
using Rgb = Eigen::Array3f;

// Rec. 709 relative luminance of a linear colour.
inline float luminance(const Rgb& c) { return 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2]; }

// The sRGB transfer function (IEC 61966-2-1), on [0, 1].
float srgb_encode(float linear);
float srgb_decode(float encoded);

}  // namespace ttool::render
