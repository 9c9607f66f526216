#pragma once
// The manifest `curvetrace batch` writes into its output folder: one entry per
// input with its outputs, their pixel hashes, the time taken and the options
// that produced them. `--resume` reads it back to skip finished work. JSON
// lives in this layer only, so the manifest's text form is produced here.
//
//   { "curvetrace_version": "0.1.0", "shard": {"index": 0, "count": 2},
//     "options": "spp=4;res=32x24;formats=png",
//     "entries": [ { "input": "scenes/a.json", "kind": "scene", "status": "rendered",
//                    "outputs": [ {"file": "a.png", "hash": "fnv1a64:0123456789abcdef"} ],
//                    "dependencies": ["scenes/a.json"],
//                    "options": "spp=4;res=32x24;formats=png", "seconds": 0.42,
//                    "finished": "2024-05-01T12:00:00Z", "error": "" } ] }

#include <string>
#include <vector>

namespace ct {

/// One file an input produced.
struct ManifestOutput {
  std::string file;  ///< path relative to the output folder
  std::string hash;  ///< "fnv1a64:<16 hex digits>" of the decoded pixel data
};

/// What happened to one input.
struct ManifestEntry {
  std::string input;   ///< as rendered (normalised path)
  std::string kind;    ///< "scene" or "sheet"
  std::string status;  ///< "rendered", "up-to-date" (skipped by --resume) or "failed"
  std::vector<ManifestOutput> outputs;
  std::vector<std::string>
      dependencies;      ///< files the outputs were made from (input, a sheet's base)
  std::string options;   ///< the options key the outputs were made with
  double seconds = 0.0;  ///< wall time of the render (of the original render when up to date)
  std::string finished;  ///< UTC time the outputs were finished, ISO 8601
  std::string error;     ///< message when failed
};

/// The manifest of one batch run (one shard).
struct BatchManifest {
  std::string version;
  int shardIndex = 0;
  int shardCount = 1;
  std::string options;
  std::vector<ManifestEntry> entries;
};

/// Pretty-printed JSON text of the manifest (keys in the order documented above).
std::string manifestToJson(const BatchManifest& manifest);

/// Parses a manifest; SceneError naming `path` for bad JSON or missing keys.
BatchManifest parseManifest(const std::string& text, const std::string& path);

}  // namespace ct
