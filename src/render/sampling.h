#pragma once
// Warps from [0,1)^2 to disks, hemispheres, cones and spheres, tabulated 1D/2D
// distributions, an orthonormal frame and the MIS power heuristic.

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <vector>

namespace ct {

inline constexpr float kPi = 3.14159265358979323846f;
inline constexpr float kInvPi = 0.31830988618379067154f;

/// Shirley-Chiu concentric map of the unit square onto the unit disk (area preserving).
glm::vec2 sampleConcentricDisk(glm::vec2 u);
/// Cosine-weighted direction about +z; pdf = cos(theta) / pi.
glm::vec3 sampleCosineHemisphere(glm::vec2 u);
/// Uniform direction on the unit sphere; pdf = 1 / (4 pi).
glm::vec3 sampleUniformSphere(glm::vec2 u);
/// Uniform direction in the cone about +z with cos(half-angle) = cosMax; pdf = 1 / (2 pi (1 - cosMax)).
glm::vec3 sampleUniformCone(glm::vec2 u, float cosMax);
/// Solid angle of a cone with cos(half-angle) = cosMax.
float coneSolidAngle(float cosMax);

/// Power heuristic with exponent 2 (Veach): weight of strategy f against g.
inline float powerHeuristic(float pdfF, float pdfG) {
  const float f = pdfF * pdfF;
  const float g = pdfG * pdfG;
  return f + g > 0.0f ? f / (f + g) : 0.0f;
}

/// Right-handed orthonormal basis with z = n (Duff et al. 2017, branchless).
struct Frame {
  glm::vec3 s, t, n;
  explicit Frame(const glm::vec3& normal);
  glm::vec3 toLocal(const glm::vec3& v) const;
  glm::vec3 toWorld(const glm::vec3& v) const;
};

/// Piecewise-constant distribution over [0, 1) with one bin per weight.
class Distribution1D {
 public:
  Distribution1D() = default;
  /// Negative weights are treated as 0; an all-zero table becomes uniform.
  explicit Distribution1D(std::vector<float> weights);
  /// Continuous sample in [0, 1); pdf is the density there; bin receives the bin index.
  float sample(float u, float& pdf, int& bin) const;
  /// Density at x in [0, 1).
  float pdf(float x) const;
  int size() const { return static_cast<int>(m_weights.size()); }
  /// Sum of the original weights divided by their count (the mean).
  float mean() const { return m_mean; }
  float weight(int bin) const { return m_weights[bin]; }

 private:
  std::vector<float> m_weights;
  std::vector<float> m_cdf;  ///< size() + 1 entries, 0 .. 1
  float m_mean = 0.0f;
};

/// Piecewise-constant 2D distribution over [0,1)^2: marginal in v (rows), conditional in u.
class Distribution2D {
 public:
  Distribution2D() = default;
  /// weights[row * width + column].
  Distribution2D(const std::vector<float>& weights, int width, int height);
  /// Sample (u, v) with density pdf with respect to area in [0,1)^2.
  glm::vec2 sample(glm::vec2 u, float& pdf) const;
  float pdf(glm::vec2 uv) const;

 private:
  std::vector<Distribution1D> m_rows;
  Distribution1D m_marginal;
};

}  // namespace ct
