#pragma once
// Film -> image files, by extension:
// - .exr: linear, scene-referred values (no exposure, no tone mapping), half or
//   float (FilmDesc::halfFloat), channels R, G, B, A (A = coverage for a transparent
//   film, 1 otherwise; colour is premultiplied by A) followed by the AOV layers
//   the film asks for: "Z" (camera-space depth, inf on a miss), "N.X" "N.Y" "N.Z"
//   (world shading normal), "albedo.R" "albedo.G" "albedo.B", "curve_id" (index
//   into the scene's curves, -1 where no curve), "t" (curve parameter),
//   "variance.R" "variance.G" "variance.B" (variance of the pixel mean).
//   Z, curve_id and t come from one ray through the pixel centre.
// - .png, .jpg, .jpeg, .tif, .tiff: 8-bit sRGB after exposure (x 2^exposure) and
//   tone mapping; RGBA with straight (un-premultiplied) alpha when the film is
//   transparent (RGB for JPEG).
// Metadata (EXR header attributes / PNG text): curvetrace:scene, curvetrace:spp,
// curvetrace:seed, curvetrace:version, curvetrace:embree_isa, curvetrace:resolution,
// curvetrace:integrator, and curvetrace:partial = "true" for an interrupted render.
// Writes are atomic (ct::writeImage); missing parent folders are created.

#include "image/image_io.h"
#include "render/film.h"
#include "scene/scene_desc.h"

#include <string>
#include <utility>
#include <vector>

namespace ct {

/// Facts about the run that go into the metadata.
struct OutputInfo {
  std::string isa;       ///< Embree ISA (TraceableScene::stats().isa)
  bool partial = false;  ///< the render was interrupted
};

/// The display transform of one linear value already multiplied by 2^exposure: tone
/// curve (none/clamp: identity; filmic: Narkowicz's fit of the ACES curve), clamped to [0, 1].
float tonemapValue(float x, Tonemap tonemap);

/// Linear RGBA + AOV image (see above).
Image filmToImage(const Film& film, const FilmDesc& desc);

/// Display-referred sRGB image in [0, 1]: RGB, or RGBA when desc.transparent and withAlpha.
Image filmToDisplayImage(const Film& film, const FilmDesc& desc, bool withAlpha = true);

/// The metadata pairs written with every output.
std::vector<std::pair<std::string, std::string>> outputMetadata(const SceneDesc& desc, const OutputInfo& info);

/// Writes the film to path in the format its extension names. Throws ImageError for
/// write failures and std::invalid_argument for an unsupported extension.
void writeFilm(const std::string& path, const Film& film, const SceneDesc& desc, const OutputInfo& info);

/// Throws std::invalid_argument when path's extension is not an output format (checked
/// before rendering so a typo does not cost a render).
void validateOutputPath(const std::string& path);

/// The version string recorded in metadata.
std::string curvetraceVersion();

}  // namespace ct
