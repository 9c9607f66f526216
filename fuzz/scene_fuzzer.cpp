// Fuzz target: scene text -> parseScene -> for every curve: evaluation at the ends,
// the middle and both sides of every joint, the exact Bezier pieces, the cubic Bezier
// conversion and the lowering to backend buffers (what `sample`, `sample --bezier` and
// `render` do with a parsed scene, minus Embree). It also parses each input a second time
// without deferring the curves (json::Deferral): both parses must make the same curves or
// throw the same message.

#include "fuzz_support.h"

#include "curves/conversion.h"
#include "geometry/curve_lowering.h"
#include "scene/json_document.h"
#include "scene/scene_parser.h"

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

namespace {

// Relative file names in the input (OBJ meshes, environment maps) resolve against
// scenes/, so the example scenes used as seeds find their files.
const std::string kScenePath = std::string(CT_SOURCE_DIR) + "/scenes/fuzz-input.json";

void exerciseCurve(const ct::CurveDesc& cd, std::uint32_t index) {
  const ct::Curve& c = *cd.curve;
  const ct::Interval dom = c.domain();
  for (double t : {dom.lo, 0.5 * (dom.lo + dom.hi), dom.hi}) {
    (void)c.evaluate(t, ct::Side::Left);
    (void)c.evaluate(t, ct::Side::Right);
  }
  for (double j : c.joints()) {
    (void)c.evaluate(j, ct::Side::Left);
    (void)c.evaluate(j, ct::Side::Right);
  }
  (void)c.bezierPieces();
  (void)c.nativeForm();
  (void)c.controlPoints();
  (void)c.controlParams();
  ct::fuzz::guarded([&] { (void)ct::toCubicBeziers(c, cd.tolerance); });
  ct::fuzz::guarded([&] { (void)ct::lowerCurve(cd, index); });
}

/// The curves a parse made (names, locations, control points), or the message it threw.
std::string outcome(const std::string& text, ct::json::Deferral deferral) {
  try {
    const ct::SceneDesc s = ct::parseSceneWith(text, kScenePath, {}, deferral);
    std::ostringstream out;
    out.precision(17);
    out << s.curves.size() << " " << s.materials.size() << " " << s.lights.size() << " " << s.objects.size() << "\n";
    for (const ct::CurveDesc& c : s.curves) {
      out << c.name << " " << c.loc.line << ":" << c.loc.column << " " << c.loc.path << " " << c.material;
      for (const ct::Vec3& p : c.curve->controlPoints()) out << " " << p.x << " " << p.y << " " << p.z;
      out << "\n";
    }
    return out.str();
  } catch (const std::runtime_error& e) {
    return std::string("runtime_error: ") + e.what();
  } catch (const std::invalid_argument& e) {
    return std::string("invalid_argument: ") + e.what();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ct::fuzz::guarded([&] {
    const ct::SceneDesc desc = ct::parseScene(text, kScenePath);
    for (std::size_t i = 0; i < desc.curves.size(); ++i) {
      exerciseCurve(desc.curves[i], static_cast<std::uint32_t>(i));
    }
  });
  ct::fuzz::guarded([&] {
    // The curves skimmed, lexed, and parsed with the rest: one outcome.
    const std::string whole = outcome(text, ct::json::Deferral::None);
    for (const ct::json::Deferral d : {ct::json::Deferral::Curves, ct::json::Deferral::CurvesLexed}) {
      const std::string deferred = outcome(text, d);
      if (deferred != whole)
        ct::fuzz::bug(d == ct::json::Deferral::Curves ? "a difference between the skimmed and the whole parse"
                                                      : "a difference between the lexed deferred and the whole parse",
                      ("deferred:\n" + deferred + "\nwhole:\n" + whole).c_str());
    }
  });
  return 0;
}
