#pragma once
// The limit of issue 7: curvetrace's own camera rays traced through bare Embree
// scenes of the same curves with nothing else in the loop (no shading, no
// sampler, no allocation), with rtcIntersect1 and with coherent 8- and 16-ray
// packets (4x2 / 4x4 pixel blocks).

#include "geometry/chords.h"
#include "geometry/curve_buffers.h"
#include "geometry/curve_split.h"
#include "geometry/traceable_scene.h"
#include "scene/scene_desc.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace ct::bench {

/// Every camera ray of an image, exactly as the renderer makes them (PixelSampler,
/// pixel filter, Camera), stored block by block: 4x4 pixel blocks in row-major block
/// order, for each block the samples s = 0..spp-1, for each sample the 16 pixels in
/// row-major order. Width and height must be multiples of 4.
struct CameraRays {
  int width = 0, height = 0, spp = 0;
  std::vector<float> ox, oy, oz, dx, dy, dz;  ///< structure of arrays
  std::vector<std::uint32_t> pixel;           ///< y * width + x of each ray
  std::size_t size() const { return pixel.size(); }
};
CameraRays makeCameraRays(const SceneDesc& desc);

/// CPU time of the whole process so far (CLOCK_PROCESS_CPUTIME_ID), seconds.
double processCpuSeconds();
/// The CPU seconds that count for work on `threads` threads: the calling thread's own
/// (CLOCK_THREAD_CPUTIME_ID) for 1, since a one-slot TBB arena runs everything on the
/// caller and idle workers left from earlier parallel phases must not be billed to it;
/// the whole process's otherwise.
double workCpuSeconds(int threads);

/// How the curves are handed to Embree.
struct RawVariant {
  std::string name;
  bool merged = true;      ///< one geometry for all curves (else one per curve, like curvetrace)
  int uniformPieces = 1;   ///< split every segment into this many pieces (when > 1)
  CurveSplit adaptive{false};  ///< or split adaptively (curvetrace's rule)
  unsigned sceneFlags = 0; ///< RTCSceneFlags
  int quality = 1;         ///< RTCBuildQuality: 0 low, 1 medium, 2 high
  /// > 0: round curves drawn as round linear polylines whose chords stay within this
  /// fraction of the segment's largest radius of the cubic (an approximation, not exact)
  double linearTolerance = 0.0;
  /// tolerance > 0: round curves drawn as curvetrace's own chords of the split pieces
  /// (geometry/chords.h, the same rule and counts), where curvetrace can draw them
  ChordRule chords = {};
};

struct RawTrace {
  double seconds = 0.0;     ///< wall clock
  double cpuSeconds = 0.0;  ///< process CPU time (robust on a loaded machine)
  std::vector<std::uint8_t> hit;  ///< per ray, in CameraRays order
  std::size_t hits = 0;
};

class RawScene {
 public:
  /// Builds the Embree scene of `curves` (lowered by curvetrace) as `variant` says; camera and
  /// imageHeight pick the flat-curve tessellation rate as curvetrace does.
  RawScene(const std::vector<const CurveBuffers*>& curves, const RawVariant& variant, const CameraDesc& camera,
           int imageHeight, int threads);
  ~RawScene();
  RawScene(const RawScene&) = delete;
  RawScene& operator=(const RawScene&) = delete;

  double buildSeconds() const { return m_buildSeconds; }
  std::size_t primitives() const { return m_primitives; }
  std::size_t bufferBytes() const { return m_bufferBytes; }
  /// packet = 1, 8 or 16; threads as for the renderer (TBB arena).
  RawTrace trace(const CameraRays& rays, int packet, int threads) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
  double m_buildSeconds = 0.0;
  std::size_t m_primitives = 0;
  std::size_t m_bufferBytes = 0;
};

/// The same camera rays, in the same 16-ray groups, through curvetrace's own scene:
/// TraceableScene::intersectCoherent, which is Embree's packet traversal and the hit
/// reconstruction, with no sampler, filter, camera, integrator or film around it. Set
/// beside the renderer's primary rays and the raw loops, it tells how a camera ray's time
/// divides between Embree, the hit and the renderer.
RawTrace traceScene(const TraceableScene& scene, const CameraRays& rays, int threads);

}  // namespace ct::bench
