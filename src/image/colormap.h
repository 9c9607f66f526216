#pragma once
// The magma colormap (perceptually uniform, black to light yellow) for heat maps.

#include <array>

namespace ct {

/// Display colour (sRGB-encoded, [0,1]) of t in [0,1] on magma.
std::array<float, 3> magma(float t);

}  // namespace ct
