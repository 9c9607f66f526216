#pragma once
// TraceableScene on Embree 3.13: the static curves merged into one curve geometry
// per Embree curve type (basis, cross-section and, for flat curves, tessellation
// rate; round curves as one round-linear geometry of chords when the render's rays
// pay for them, chords.h), one geometry per moving curve, except that curves sharing one motion (a
// model's strands) are drawn like static ones in a scene of their own that one
// motion-blurred Embree instance moves, one sphere geometry for all end
// caps, kink joints and overlay points, one round-linear geometry for all
// control polygons and arrow shafts, one cone geometry for all arrow heads,
// one sphere and one quad geometry for the objects and one triangle geometry
// per mesh. Hits are reconstructed in double precision (hit_shading in
// embree_hits.cpp); ray_offset.h explains how secondary rays start.

#include "geometry/chords.h"
#include "geometry/curve_buffers.h"
#include "geometry/embree_handles.h"
#include "geometry/traceable_scene.h"

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace ct {

class MotionPath;

class EmbreeTraceableScene final : public TraceableScene {
 public:
  /// Throws std::invalid_argument for bad scene input (naming the curve or object)
  /// and std::runtime_error for Embree errors (naming the RTCError).
  EmbreeTraceableScene(const SceneDesc& desc, const GeometryOptions& options,
                       const std::function<void(const std::string&)>& warn);

  bool intersect(const Ray& ray, SurfaceHit& hit) const override;
  /// Packets of 16 (rtcIntersect16, coherent context).
  void intersectCoherent(const Ray* rays, int n, SurfaceHit* hits, bool* found) const override;
  bool occluded(const Ray& ray) const override;
  Ray spawnRay(const SurfaceHit& from, const Vec3f& dir, float tfar) const override;
  Ray spawnRayTo(const SurfaceHit& from, const Vec3f& to) const override;
  Aabb bounds() const override { return m_bounds; }
  const BuildStats& stats() const override { return m_stats; }

  /// The flat-curve tessellation rate chosen for a curve (0 unless its style is Flat).
  int tessellationRate(std::size_t curve) const { return m_curveInfo.at(curve).tessellationRate; }
  /// Embree geometries holding curves: one per curve type of the static curves and of each
  /// motion instance, plus one per moving curve that has its motion to itself.
  std::size_t curveGeometryCount() const { return m_groups.size() + m_movingCurveCount; }
  /// Embree instances moving curves that share a motion (embree_instances.cpp).
  std::size_t motionInstanceCount() const { return m_instances.size(); }

 private:
  enum class GeomKind : std::uint8_t { Curve, CurveGroup, CurveChords, AuxSpheres, OverlayLines, OverlayCones, ObjectSpheres, Quads, Mesh, Instance };
  struct GeomInfo {
    GeomKind kind;
    std::uint32_t index;  ///< curve index (Curve), group index (CurveGroup, CurveChords), mesh index (Mesh) or instance index (Instance)
    std::int32_t part = -1;  ///< index into m_moving for geometry that moves (embree_motion.cpp)
  };
  struct CurveInfo {
    int material = 0;
    int tessellationRate = 0;
    int drawnRate = 0;  ///< flat: the rate for the split buffers (m_drawn)
    std::int32_t moving = -1;  ///< index into m_moving of the curve geometry's part, -1 = static
    std::int32_t instance = -1;  ///< index into m_instances when it moves with others, else -1
    bool chords = false;  ///< traced as round linear chords (chords.h); then it has no aux spheres
  };
  /// A sphere belonging to a curve: end cap (a hemisphere facing axis()), kink joint or
  /// overlay point (full spheres, axis() = 0). Its centre and radius are the float vertex
  /// Embree intersects (AuxSphereSet), which the hit is reconstructed around; the rest is
  /// packed into 32 bytes, since a strand has two (80 bytes with the centre, radius and
  /// tangent in double: 96 MB more for 10^6 strands, held twice while building).
  struct AuxSphere {
    glm::vec3 tangent{0.0f};  ///< unit curve tangent for caps and joints
    std::uint32_t curveIndex = 0;
    double param = 0.0;
    std::int32_t material = 0;
    std::int8_t facing = 0;  ///< caps: -1 (start, facing back along the tangent) or +1 (end); else 0
    bool overlay = false;
    Vec3 axis() const { return static_cast<double>(facing) * Vec3(tangent); }
  };
  static_assert(sizeof(AuxSphere) <= 32, "two per strand: keep the record packed");
  /// Spheres as Embree draws them (x, y, z, radius) and their AuxSphere records, index by index.
  struct AuxSphereSet {
    std::vector<glm::vec4> vertices;
    std::vector<AuxSphere> records;
    std::size_t size() const { return records.size(); }
    bool empty() const { return records.empty(); }
    void push_back(const glm::vec4& vertex, const AuxSphere& record) {
      vertices.push_back(vertex);
      records.push_back(record);
    }
  };
  /// Static curves of one Embree curve type, drawn as one geometry: one geometry for
  /// 10^5 strands builds and traces 1.2-1.7x faster than 10^5 geometries (docs/performance.md).
  struct CurveGroup {
    CurveBuffers drawn;                  ///< the traced segments of all its curves, indices rebased
    std::vector<std::uint32_t> curveOf;  ///< per segment: index into SceneDesc::curves
    int tessellationRate = 0;            ///< flat curves: the rate all of them asked for
    std::int32_t instance = -1;          ///< the motion instance whose scene holds it; -1: the top-level scene
    /// Chords (chords.h): Embree traces these round linear chains in place of `drawn`,
    /// whose exact pieces the hits are projected onto.
    bool chords = false;
    std::vector<glm::vec4> chordVertices;
    std::vector<std::uint32_t> chordIndices;
    std::vector<std::uint8_t> chordFlags;
    std::vector<std::uint32_t> chordPiece;  ///< per chord: its piece (segment of `drawn`)
    std::vector<std::uint32_t> chordFirst;  ///< per piece: its first chord; one more entry at the end
  };
  /// One linear segment of an overlay tube or cone.
  struct LineRecord {
    std::uint32_t curveIndex = 0;
    double t0 = 0.0;
    double t1 = 0.0;
    int material = -1;
  };
  struct ObjectPrim {
    std::uint32_t objectIndex = 0;
    int material = 0;
  };
  struct MeshData {
    std::vector<glm::vec4> vertices;  ///< xyz + padding
    std::vector<std::array<std::uint32_t, 3>> triangles;
    ObjectPrim prim;
  };
  /// Segments of linear geometry sharing one Embree geometry.
  struct LineSet {
    std::vector<glm::vec4> vertices;
    std::vector<std::uint32_t> indices;
    std::vector<std::uint8_t> flags;
    std::vector<LineRecord> records;
  };

  // Build (embree_scene.cpp).
  void lowerCurves(const SceneDesc& desc, const GeometryOptions& options,
                   const std::function<void(const std::string&)>& warn);
  void addCurveSpheres(const SceneDesc& desc);
  void addOverlays(const SceneDesc& desc);
  void addObjects(const SceneDesc& desc);
  void commitGeometries();
  void commitCurveGroups();
  /// Fills the chord chains of a group whose curves are traced as chords, from its exact pieces.
  void makeChords(CurveGroup& group);
  /// body(i) for i in [0, n) on the build's threads (in order on one thread).
  void parallelFor(std::size_t n, const std::function<void(std::size_t)>& body) const;
  /// Commits g and attaches it to the top-level scene, or to motion instance `instance`'s.
  std::uint32_t attach(RTCGeometry g, GeomKind kind, std::uint32_t index, std::int32_t instance = -1);
  /// The sphere geometry of end caps, joints and overlay points, with the cap filter.
  void attachAuxSpheres(AuxSphereSet& spheres, std::int32_t instance = -1);
  /// Keeps the outer half of end caps only; the geometry's user data is its AuxSphereSet.
  static void auxSphereFilter(const RTCFilterFunctionNArguments* args);

  // Motion blur (embree_motion.cpp): the geometry of curves and objects with a motion is
  // moved out of the shared static geometries into parts of their own, each an Embree
  // geometry with K time steps of vertex buffers over the frame's shutter interval.
  /// One moving Embree geometry: the rest-pose data of its kind (as in the static members),
  /// the rigid pose at each of its K time steps and the K vertex (tangent, normal) buffers.
  struct MovingPart {
    GeomKind kind = GeomKind::Curve;
    std::uint32_t owner = 0;            ///< curve index (Curve, AuxSpheres, Overlay*) or object index
    std::vector<Affine> poses;          ///< K = poses.size() >= 1
    AuxSphereSet aux;                   ///< AuxSpheres (rest pose)
    LineSet lines;                      ///< OverlayLines, OverlayCones
    std::vector<glm::vec4> vertices;    ///< ObjectSpheres (xyzr), Quads (xyz)
    std::vector<std::array<std::uint32_t, 4>> quads;
    MeshData mesh;                      ///< Mesh
    ObjectPrim prim;                    ///< ObjectSpheres, Quads
    CurveBuffers curve;                 ///< Curve: the segments as traced, rest pose
    std::vector<std::vector<glm::vec4>> stepVertices, stepTangents, stepNormals;
    /// The affine map Embree's linear interpolation of the step buffers amounts to at ray time.
    Affine at(float time) const;
  };
  /// The interpolated pose at ray time `time` in [0, 1] of K poses at evenly spaced times,
  /// as Embree interpolates time steps (vertex buffers or instance matrices) linearly.
  static Affine interpolatePoses(const std::vector<Affine>& poses, float time);
  /// Moves the spheres of m_aux whose curve has a set to go to (sinkOf: null to stay), in order.
  void moveAuxSpheresOut(const std::function<AuxSphereSet*(std::uint32_t curve)>& sinkOf);
  /// Extends box by the spheres (x, y, z, radius w) of v.
  static void extendBySpheres(Aabb& box, const std::vector<glm::vec4>& v);
  /// The poses at the time steps chooseTimeSteps picks for what `localBox` holds.
  static std::vector<Affine> posesFor(const MotionPath& motion, Interval shutter, const Aabb& localBox);
  void splitMovingGeometry(const SceneDesc& desc);
  void bindMovingCurve(RTCGeometry g, std::size_t curve);
  void commitMovingGeometries();
  void fillMovingHit(const Ray& ray, const RTCRayHit& rh, const Vec3& x, const Vec3& d, const Vec3& ng,
                     SurfaceHit& hit) const;
  static void movingAuxFilter(const RTCFilterFunctionNArguments* args);

  // Shared motion (embree_instances.cpp). Moving curves that share one MotionPath (the
  // strands of a curve file entry with a motion) are lowered, split and merged as static
  // curves are, but into a scene of their own in the motion's local frame, which one Embree
  // instance with K time-step transforms moves. Per-curve motion geometries would hold K
  // copies of every vertex and make Embree build a motion-blur BVH over them: 10^4 strands
  // built 18x slower and traced 3x slower that way (geometry_bench, docs/performance.md).
  struct MotionInstance {
    SceneRef scene;                       ///< the member curves in the motion's local frame
    std::vector<GeomInfo> geoms;          ///< indexed by geomID within `scene`
    AuxSphereSet aux;                     ///< the members' end caps and kink joints
    const MotionPath* motion = nullptr;   ///< the members' shared motion; the SceneDesc's, read only while building
    std::vector<Affine> poses;            ///< K >= 1 transforms, as MovingPart::poses
  };
  void gatherMotionInstances(const SceneDesc& desc);
  void commitMotionInstanceParts(const SceneDesc& desc);
  void commitMotionInstances();
  void fillInstanceHit(const Ray& ray, const RTCRayHit& rh, SurfaceHit& hit) const;

  // Hits (embree_hits.cpp).
  void fillHit(const Ray& ray, const RTCRayHit& rh, SurfaceHit& hit) const;
  /// A piece in Bezier form with the foot of a hit point on it.
  struct ProjectedPiece {
    std::array<glm::dvec4, 4> bz;
    BezierFoot foot;
  };
  /// chordPiece: Embree hit a chord of this piece (x and ng are on the chord tube, and the
  /// foot of x on the piece is found already; u is its u); else u is Embree's, the guess
  /// the projection starts from.
  void fillCurveHit(const CurveBuffers& b, std::uint32_t curve, std::uint32_t prim, double u, const Vec3& x,
                    const Vec3& d, const Vec3& ng, SurfaceHit& hit,
                    const ProjectedPiece* chordPiece = nullptr) const;
  /// Sphere k of `set` hit at x (in the set's frame).
  static void fillAuxSphereHit(const AuxSphereSet& set, std::uint32_t k, const Vec3& x, const Vec3& d,
                               const Vec3& ng, SurfaceHit& hit);
  /// An overlay line or cone from pa to pb (radii ra, rb; world space) hit at x, local u.
  static void fillLineHit(const LineRecord& rec, const Vec3& pa, const Vec3& pb, double ra, double rb,
                          double u, const Vec3& x, const Vec3& d, const Vec3& ng, SurfaceHit& hit);

  EmbreeErrorLog m_errors;  // first member: outlives the device that calls it
  int m_threads = 0;        ///< GeometryOptions::threads, for the build
  ChordRule m_chordRule;  ///< from GeometryOptions and the camera (lowerCurves)
  DeviceRef m_device;
  SceneRef m_scene;
  std::vector<GeomInfo> m_geoms;  ///< indexed by geomID

  // The lowered buffers of each curve and the split pieces Embree draws for it (curve_split.h;
  // null: the lowered ones, so that 10^6 unsplit strands do not hold 10^6 empty buffers).
  // Only while building, and only for curves that are not staged (below): the geometries
  // keep what hits need.
  std::vector<std::unique_ptr<CurveBuffers>> m_curves;
  std::vector<std::unique_ptr<CurveBuffers>> m_drawn;
  /// What Embree draws for curve i (moving curves are drawn as lowered); not for staged curves.
  const CurveBuffers& tracedCurve(std::size_t i) const {
    return !m_drawn[i] || m_curveInfo[i].moving >= 0 ? *m_curves[i] : *m_drawn[i];
  }

  // Staging. A plain curve (static, without overlay) is needed after lowering only for its
  // end caps and joints and for its place in a merged geometry, so it is lowered, split and
  // capped in a block of curves by one thread, straight into the block's packed buffers.
  // 10^6 strands then never hold 10^6 lowered buffers (352 bytes each) at once; the packed
  // data is what the merged geometries copy, in curve order, so nothing else changes.
  struct StagedCurve {
    bool staged = false;
    std::uint32_t part = 0;                   ///< index into StagedBlock::parts
    std::uint32_t vertex = 0, vertices = 0;   ///< its range in the part's vertex arrays
    std::uint32_t segment = 0, segments = 0;  ///< its range in the part's segment arrays
    std::uint32_t sphere = 0, spheres = 0;    ///< its range in StagedBlock::spheres
    std::uint32_t lowered = 0;                ///< segments as lowered (before splitting)
    std::uint32_t chords = 0;                 ///< its chords, if it can be traced as chords (else 0)
  };
  /// The block's curves of one Embree curve type: what a CurveGroup gathers from each block.
  struct StagedPart {
    CurveBuffers buffers;
    int rate = 0;  ///< flat tessellation rate (0 unless flat)
    bool chords = false;  ///< its curves can be traced as chords
  };
  struct StagedBlock {
    std::vector<StagedPart> parts;    ///< one per curve type met in the block
    std::vector<StagedCurve> curves;  ///< one per curve of the block, in order
    AuxSphereSet spheres;             ///< the staged curves' caps and joints, in curve order
  };
  std::size_t m_blockSize = 1;
  std::vector<StagedBlock> m_staged;
  const StagedCurve& staged(std::size_t i) const {
    return m_staged[i / m_blockSize].curves[i % m_blockSize];
  }
  /// emit(vertex, AuxSphere) for each end cap and kink joint of curve `index`, lowered as b.
  template <class Emit>
  static void forEachCurveSphere(const CurveBuffers& b, const CurveDesc& cd, std::uint32_t index, Emit&& emit);
  std::vector<CurveInfo> m_curveInfo;
  std::vector<CurveGroup> m_groups;
  std::size_t m_movingCurveCount = 0;
  AuxSphereSet m_aux;
  LineSet m_lines;  ///< round linear: control polygons, arrow shafts
  LineSet m_cones;  ///< cone linear: arrow heads
  std::vector<glm::vec4> m_sphereVertices;
  std::vector<ObjectPrim> m_spherePrims;
  std::vector<glm::vec4> m_quadVertices;
  std::vector<std::array<std::uint32_t, 4>> m_quadIndices;
  std::vector<ObjectPrim> m_quadPrims;
  std::vector<MeshData> m_meshes;
  std::vector<std::unique_ptr<MovingPart>> m_moving;  ///< stable addresses: filter user data
  std::vector<std::unique_ptr<MotionInstance>> m_instances;  ///< stable addresses: filter user data

  Aabb m_bounds;
  float m_sceneScale = 0.0f;
  BuildStats m_stats;
};

}  // namespace ct
