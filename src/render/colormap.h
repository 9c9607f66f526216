#pragma once
// Colour maps for the debug integrator, returning LINEAR RGB (the film is
// linear; PNG output encodes sRGB), so that a PNG written with tonemap "none"
// shows the map's intended display colours.

#include <glm/vec3.hpp>

#include <cstdint>

namespace ct {

/// A perceptually ordered dark-violet -> blue -> green -> yellow map (viridis-like),
/// piecewise linear between key colours; x is clamped to [0, 1].
glm::vec3 viridis(float x);

/// A distinct, saturated colour for an integer id (hash-based hue).
glm::vec3 idColor(std::uint32_t id);

/// sRGB transfer function and its inverse (per channel, for values in [0, 1]).
float srgbToLinear(float c);
float linearToSrgb(float c);

}  // namespace ct
