#pragma once
// Small scenes built in code for the render tests (no JSON involved).

#include "geometry/traceable_scene.h"
#include "render/renderer.h"
#include "scene/scene_desc.h"

#include <memory>
#include <string>
#include <vector>

namespace ct::test {

/// An orthographic camera on +z looking at the origin, view height `viewHeight`, and a
/// film of width x height pixels with a one-pixel box filter, tonemap none, the given spp.
SceneDesc orthoScene(int width, int height, double viewHeight, int spp);

/// Adds a round (or other shape) curve with constant radius; returns its index.
int addCurve(SceneDesc& scene, std::unique_ptr<Curve> curve, double radius,
             CurveDesc::Shape shape = CurveDesc::Shape::Round);

/// The cubic Bezier of the straight segment from (-half, 0, 0) to (half, 0, 0), its control
/// points evenly spaced (so the parameter is proportional to arc length).
std::unique_ptr<Curve> straightLineX(double half);

/// Builds the traceable scene (warnings are collected into `warnings` when given).
std::unique_ptr<TraceableScene> build(const SceneDesc& scene, std::vector<std::string>* warnings = nullptr);

/// Builds and renders with the given thread count.
RenderResult buildAndRender(const SceneDesc& scene, int threads = 2);

/// Number of consecutive pixels with alpha >= 0.5 in column x (the longest run).
int coveredRunInColumn(const Film& film, int x);

}  // namespace ct::test
