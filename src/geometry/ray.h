#pragma once
// Single-precision rays and hits shared by geometry/ and render/.

#include <glm/vec3.hpp>

#include <cstdint>
#include <limits>

namespace ct {

using Vec3f = glm::vec3;

struct Ray {
  Vec3f origin{0.0f};
  Vec3f direction{0.0f, 0.0f, 1.0f};  ///< need not be normalised; distances are in units of |direction|
  float tnear = 0.0f;
  float tfar = std::numeric_limits<float>::infinity();
  float time = 0.0f;  ///< shutter time in [0, 1] (motion blur)
};

/// What was hit. Kind tells how curveIndex / objectIndex are to be read.
struct SurfaceHit {
  enum class Kind { Curve, Overlay, Object } kind = Kind::Object;
  float distance = 0.0f;        ///< ray parameter of the hit
  Vec3f position{0.0f};
  /// True unit surface normal: outward on closed surfaces (round tubes and their caps,
  /// spheres, cones; so it faces along the ray when a tube is hit from inside), facing
  /// against the ray on two-sided ones (flat and oriented ribbons, quads, meshes).
  Vec3f geometricNormal{0.0f};
  Vec3f shadingNormal{0.0f};    ///< on the side of geometricNormal; flat curves: the normal of the tube they stand for
  Vec3f tangent{0.0f};          ///< unit curve direction dp/dt for curves, a surface tangent otherwise
  std::uint32_t curveIndex = 0;   ///< index into SceneDesc::curves (Curve and Overlay hits)
  std::uint32_t objectIndex = 0;  ///< index into SceneDesc::objects (Object hits)
  double curveParam = 0.0;        ///< global curve parameter t at the hit (Curve hits)
  float across = 0.0f;            ///< across-width coordinate in [-1, 1] (0 on the axis side facing the ray)
  float radius = 0.0f;            ///< local tube radius / ribbon half-width / sphere radius (0: flat objects)
  int material = 0;               ///< index into SceneDesc::materials; -1 = built-in overlay material
  std::uint32_t geomID = 0;       ///< backend ids, for self-intersection handling
  std::uint32_t primID = 0;
  float time = 0.0f;              ///< Ray::time of the ray that found it; rays spawned here keep it
  /// How far the traced surface may lie from the exact one here (chords.h; 0 when exact):
  /// rays spawned here start that much further out, since shading places them on the exact tube.
  float surfaceSlack = 0.0f;
};

}  // namespace ct
