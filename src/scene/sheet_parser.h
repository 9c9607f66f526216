#pragma once
// Sheet file -> SheetDesc. A sheet is a JSON object with a `cells` array:
//
//   {
//     "title": "Same points, every curve type",      optional
//     "base": "scene.json" | { ...scene... },         the scene every cell starts from
//     "patch": { ... },                               RFC 7386 merge patch applied to the base for
//     every cell "columns": ["uniform", "chordal"] | 3,          column headers, or just a count
//     "rows": ["Catmull-Rom"] | 1,                    row headers, or a count
//     "cell_size": [320, 240],                        pixels; each cell's film resolution
//     "margin": 16, "gap": 8,                         pixels
//     "background": [1, 1, 1], "text_color": [0.08, 0.08, 0.08],   display (sRGB) colours
//     "font": "/path/to/font.ttf",                    default DejaVu Sans
//     "title_size": 22, "header_size": 16, "caption_size": 13,     pixels
//     "cell_images": "cells",                         also write each cell's image into this folder
//     "cells": [
//       { "row": 0, "column": 1,                      optional: default is the next free place,
//       row-major
//         "name": "bezier", "caption": "Bezier",
//         "patch": { ... },                           RFC 7386 merge patch on top of the sheet's
//         "set": { "/curves/0/type": "bezier" },      then `--set`-style JSON pointer assignments
//         "plot": { "type": "bezier", "degree": 3, "title": false, "spp": 16 }   or a basis plot
//         instead
//       } ]
//   }
//
// Merge patches replace arrays as a whole (RFC 7386 section 2), so changing one
// curve of a list is a job for `set`; `null` in a patch deletes a key. Errors
// name the sheet file, line, column and JSON pointer of the cell; errors inside
// the patched scene add the pointer within that scene.

#include "scene/scene_parser.h"
#include "scene/sheet_desc.h"

#include <string>
#include <vector>

namespace ct {

/// Command-line overrides; 0 keeps what the sheet says.
struct SheetOverrides {
  int spp = 0;
  int cellWidth = 0;
  int cellHeight = 0;
};

/// Reads and validates a sheet and every cell's scene.
SheetDesc loadSheet(const std::string& path, const SheetOverrides& overrides = {});

/// The same from text in memory; `path` names it in messages and anchors relative file names.
SheetDesc parseSheet(const std::string& text, const std::string& path,
                     const SheetOverrides& overrides = {});

/// True when the file holds a sheet (a JSON object with a `cells` key) rather than a scene.
/// SceneError when it cannot be read or is not JSON.
bool isSheetFile(const std::string& path);

/// A scene from JSON text after applying RFC 7386 merge patches (each a JSON object text)
/// in order, then `--set` overrides. Errors in the result carry its JSON pointers, but no
/// line numbers (the patched document exists only in memory).
SceneDesc parsePatchedScene(const std::string& text, const std::string& path,
                            const std::vector<std::string>& mergePatches,
                            const std::vector<SceneOverride>& overrides = {});

/// The whole text of a file; SceneError naming it when it cannot be read.
std::string readSceneText(const std::string& path);

}  // namespace ct
