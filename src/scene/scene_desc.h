#pragma once
// The plain scene description: what the JSON file says, validated, with
// source locations, and nothing of JSON or Embree. scene_parser.h produces it;
// geometry/ and render/ consume it. Defaults here are the documented defaults
// (docs/scene-format.md); units are world units, degrees for angles.

#include "curves/curve.h"
#include "curves/motion_path.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ct {

/// A file's name as locations refer to it. Names are interned: kept once, for the life of the
/// process, which meets only a few (its scenes, sheets and the files they read). So the 10^6
/// curves of one scene share one copy, and copying a location copies a pointer. A copy each
/// was 32 bytes per curve, and a heap block more for a name longer than 15 characters: 67 MiB
/// at 10^6 curves under a 43-character path.
class FileName {
 public:
  FileName() = default;
  FileName(std::string_view name);  // implicit, as the string it stands for
  FileName(const std::string& name) : FileName(std::string_view(name)) {}
  FileName(const char* name) : FileName(std::string_view(name)) {}
  const std::string& str() const;
  operator const std::string&() const { return str(); }
  bool empty() const { return str().empty(); }
  friend bool operator==(const FileName& a, std::string_view b) { return a.str() == b; }
  friend std::ostream& operator<<(std::ostream& out, const FileName& f);

 private:
  const std::string* m_name = nullptr;  ///< null: the empty name
};

/// Where a value came from: file, JSON pointer and (when known) line and column.
struct SourceLoc {
  FileName file;
  std::string path;  ///< JSON pointer, e.g. "/curves/3/points"
  int line = 0;
  int column = 0;
};

struct CameraDesc {
  enum class Type { Perspective, Orthographic } type = Type::Perspective;
  Vec3 eye{0.0, 0.0, 5.0};
  Vec3 lookAt{0.0, 0.0, 0.0};
  Vec3 up{0.0, 1.0, 0.0};
  double fov = 40.0;           ///< vertical field of view, degrees (perspective)
  double height = 2.0;         ///< view height in world units (orthographic)
  double aperture = 0.0;       ///< thin-lens aperture radius; 0 = pinhole
  double focusDistance = 0.0;  ///< 0 = distance from eye to look_at
  /// Motion (scene_time.h): the eye follows `path` when set (then `eye` is unused), looking at
  /// look_at or along the direction of travel (LookVelocity).
  std::shared_ptr<const MotionPath> path;
  enum class Look { Point, Velocity } look = Look::Point;
  Interval shutter{0.0, 0.0};  ///< exposure, seconds relative to the frame time; empty = instantaneous
};

enum class Tonemap { None, Clamp, Filmic };
enum class PixelFilter { Box, Gaussian, BlackmanHarris };
/// Extra EXR layers.
enum class Aov { Depth, Normal, Albedo, CurveId, CurveParam, Variance };

struct FilmDesc {
  int width = 640;
  int height = 360;
  int spp = 16;
  std::uint64_t seed = 0;
  double exposure = 0.0;  ///< stops: pixel values are scaled by 2^exposure before tone mapping
  Tonemap tonemap = Tonemap::Filmic;
  bool transparent = false;  ///< alpha = coverage, background not drawn
  PixelFilter filter = PixelFilter::BlackmanHarris;
  double filterRadius = 1.5;  ///< pixels (box uses 0.5)
  std::vector<std::string> outputs;  ///< file names; the format follows the extension
  std::vector<Aov> aovs;
  bool halfFloat = true;  ///< EXR pixel type
};

struct IntegratorDesc {
  enum class Type { Path, Ao, Debug } type = Type::Path;
  enum class Debug { Normal, CurveId, T, Speed, Curvature } debug = Debug::Normal;
  int maxDepth = 8;
  double aoDistance = 1.0;  ///< world units; occlusion rays longer than this miss
};

/// How curves are handed to the ray-tracing backend (`"geometry"` in a scene file). Long cubic
/// segments are drawn as shorter exact pieces (geometry/curve_split.h): the image does not
/// change, tracing gets faster and the build slower (docs/performance.md). Round pieces are
/// then traced as round linear chords within a stated tolerance (geometry/chords.h).
struct GeometryDesc {
  bool split = true;
  double splitLengthRatio = 16.0;   ///< target piece length, in units of the segment's largest radius
  double splitMaxTurnDegrees = 30.0;
  int splitMaxPieces = 16;          ///< per segment
  double splitPiecesPerRay = 0.15;  ///< most extra pieces per ray the render traces; 0 = no limit
  /// Most extra pieces per ray a finer length ratio may cost (curve_split.h); 0 = never refine.
  /// Unset: CurveSplit's default for the path tracer, 0 for the debug and AO integrators (their
  /// camera rays gained nothing below 10^5 strands; docs/performance.md, "Eighth session").
  /// A scene that sets split_length_ratio and not this gets 0: its ratio is used as given.
  std::optional<double> splitRefinePiecesPerRay;
  /// > 0: round cubic curves are traced as round linear chords within this fraction of their
  /// radius (geometry/chords.h; an approximation of the surface, hits are shaded exactly); 0: exact.
  double chordTolerance = 0.05;
  double chordPixelTolerance = 0.1;  ///< and within this fraction of a pixel from the camera; 0: no pixel bound
  double chordsPerRay = 4.0;         ///< most extra chords per ray the render traces; 0 = no limit
};

struct LightDesc {
  enum class Type { Distant, Point, Sphere, Quad, Sky, Environment } type = Type::Distant;
  Vec3 direction{0.0, 1.0, 0.0};  ///< distant: from the scene towards the light
  Vec3 position{0.0, 5.0, 0.0};   ///< point, sphere centre, quad corner
  Vec3 color{1.0};
  double intensity = 1.0;
  double angle = 0.5;    ///< distant: angular diameter in degrees
  double radius = 0.5;   ///< sphere
  Vec3 edge1{1.0, 0.0, 0.0};  ///< quad: corner + s edge1 + u edge2
  Vec3 edge2{0.0, 0.0, 1.0};
  Vec3 horizonColor{1.0};  ///< sky: gradient from horizon to zenith (both = constant sky)
  Vec3 zenithColor{1.0};
  std::string file;  ///< environment: lat-long image (resolved path)
  double rotation = 0.0;  ///< environment: rotation about +y, degrees
  SourceLoc loc;
};

/// Fibre parameters of the `hair` material (Chiang et al. 2016; see render/hair_bsdf.h).
struct HairDesc {
  /// Where the absorption inside the fibre comes from.
  enum class Absorption { Melanin, Coefficient, Color } absorption = Absorption::Melanin;
  double eumelanin = 1.3;    ///< melanin concentrations (Melanin); 1.3 = brown
  double pheomelanin = 0.0;
  Vec3 sigmaA{0.0};          ///< absorption per unit fibre radius (Coefficient)
  double betaM = 0.3;        ///< longitudinal roughness in [0, 1]
  double betaN = 0.3;        ///< azimuthal roughness in [0, 1]
  double alpha = 2.0;        ///< cuticle scale tilt, degrees
  double ior = 1.55;         ///< of the fibre
};

struct MaterialDesc {
  enum class Type { Diffuse, Conductor, Plastic, Emissive, Hair } type = Type::Diffuse;
  std::string name;
  Vec3 color{0.8};         ///< hair: the target colour of the Color absorption mode
  double roughness = 0.3;  ///< GGX alpha = roughness^2
  double ior = 1.5;        ///< plastic coating
  double emission = 1.0;   ///< emissive: radiance = color * emission
  HairDesc hair;           ///< hair only
};

/// The radius values of one curve, a vector of doubles in the size of std::vector. Hair
/// scenes hold millions of curves, nearly all with one value (constant) or two (a taper),
/// so up to two are kept in place: a std::vector cost each of them a heap block (32 bytes
/// with malloc's header) and an allocation while loading. Per-point radii go on the heap.
class RadiusValues {
 public:
  using value_type = double;
  using iterator = double*;
  using const_iterator = const double*;

  RadiusValues() = default;
  RadiusValues(std::initializer_list<double> v) { assign(v.begin(), v.size()); }
  RadiusValues(const RadiusValues& o) { assign(o.data(), o.size()); }
  RadiusValues(RadiusValues&& o) noexcept { take(o); }
  RadiusValues& operator=(const RadiusValues& o) {
    if (this != &o) assign(o.data(), o.size());
    return *this;
  }
  RadiusValues& operator=(RadiusValues&& o) noexcept {
    if (this != &o) {
      release();
      take(o);
    }
    return *this;
  }
  RadiusValues& operator=(std::initializer_list<double> v) {
    assign(v.begin(), v.size());
    return *this;
  }
  ~RadiusValues() { release(); }

  std::size_t size() const { return m_size; }
  bool empty() const { return m_size == 0; }
  double* data() { return onHeap() ? m_store.heap : m_store.local; }
  const double* data() const { return onHeap() ? m_store.heap : m_store.local; }
  double* begin() { return data(); }
  double* end() { return data() + m_size; }
  const double* begin() const { return data(); }
  const double* end() const { return data() + m_size; }
  double& operator[](std::size_t i) { return data()[i]; }
  const double& operator[](std::size_t i) const { return data()[i]; }
  /// operator[] that throws std::out_of_range past the end.
  double at(std::size_t i) const;

  void clear() { m_size = 0; }
  void push_back(double v);
  /// New values are 0.
  void resize(std::size_t n);

  friend bool operator==(const RadiusValues& a, const RadiusValues& b);
  friend bool operator==(const RadiusValues& a, const std::vector<double>& b);

 private:
  static constexpr std::uint32_t kLocal = 2;
  bool onHeap() const { return m_capacity > kLocal; }
  void assign(const double* v, std::size_t n);
  void reserve(std::size_t n);
  void take(RadiusValues& o) noexcept;
  void release() noexcept;

  std::uint32_t m_size = 0;
  std::uint32_t m_capacity = kLocal;
  union Store {
    double local[kLocal];
    double* heap;
  } m_store{};
};
static_assert(sizeof(RadiusValues) == sizeof(std::vector<double>), "one per strand");

/// Radius along a curve: constant, linear taper in t from r0 to r1, or one per control point.
struct RadiusSpec {
  enum class Kind : std::uint8_t { Constant, Taper, PerPoint } kind = Kind::Constant;
  RadiusValues values{0.02};
};

/// The extra geometry drawn with a curve for teaching: control points as
/// spheres, the control polygon as thin tubes, velocity arrows s(t) at given t.
struct OverlayDesc {
  std::vector<double> velocityAt;  ///< parameters at which to draw s(t)
  double pointRadius = 0.0;   ///< 0 = 2.5 x curve radius
  double lineRadius = 0.0;    ///< 0 = 0.4 x curve radius
  double arrowScale = 0.25;   ///< arrow length = arrowScale * |s(t)|
  int material = -1;          ///< -1 = built-in overlay material
  bool enabled = false;
  bool points = true;
  bool polygon = true;
};

/// One curve of the scene. Hair scenes hold millions, so the members are ordered to leave
/// no padding, the location's file name is shared and one or two radii are kept in place
/// (232 bytes; 280 before, and a heap block for the radius).
struct CurveDesc {
  std::string name;
  std::unique_ptr<Curve> curve;
  std::shared_ptr<const MotionPath> motion;  ///< null = static; else the points are local to the moving frame
  RadiusSpec radius;
  Vec3 ribbonUp{0.0};        ///< ribbon: zero = rotation-minimising frame
  double tolerance = 0.0;    ///< Bezier conversion tolerance; 0 = default
  int material = 0;          ///< index into SceneDesc::materials
  enum class Shape : std::uint8_t { Round, Flat, Ribbon, Polyline } shape = Shape::Round;
  enum class PolylineStyle : std::uint8_t { Round, Cone, Flat } polylineStyle = PolylineStyle::Round;
  bool endCaps = true;       ///< round tubes: spheres closing the ends
  OverlayDesc overlay;
  SourceLoc loc;
};
static_assert(sizeof(CurveDesc) <= 232, "one per strand: keep the members free of padding");

struct ObjectDesc {
  enum class Type { Sphere, Quad, Mesh } type = Type::Sphere;
  Vec3 center{0.0};
  double radius = 1.0;
  Vec3 corner{-1.0, 0.0, -1.0};  ///< quad: corner + s edge1 + u edge2, s, u in [0, 1]
  Vec3 edge1{2.0, 0.0, 0.0};
  Vec3 edge2{0.0, 0.0, 2.0};
  std::vector<Vec3> vertices;                        ///< mesh (loaded from OBJ)
  std::vector<std::array<std::uint32_t, 3>> triangles;
  int material = 0;
  std::shared_ptr<const MotionPath> motion;  ///< null = static; else the geometry is local to the moving frame
  SourceLoc loc;
};

/// Scene time of a render: frame / fps seconds (scene_time.h).
struct AnimationDesc {
  double fps = 24.0;
  double frame = 0.0;
};

struct SceneDesc {
  std::string file;  ///< the scene file, for messages and metadata
  CameraDesc camera;
  FilmDesc film;
  IntegratorDesc integrator;
  GeometryDesc geometry;
  Vec3 background{0.0};
  std::vector<LightDesc> lights;
  std::vector<MaterialDesc> materials;  ///< never empty after parsing (a default diffuse)
  std::vector<CurveDesc> curves;
  std::vector<ObjectDesc> objects;
  AnimationDesc animation;
};

}  // namespace ct
