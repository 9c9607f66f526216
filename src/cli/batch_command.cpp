// curvetrace batch SCENE_OR_SHEET... --out-dir DIR [--jobs N] [--threads N]
//   [--shard i/N] [--resume] [--spp N] [--res WxH] [--format png,exr]
//   [--manifest FILE] [--dry-run] [--quiet]
// Renders many scene and sheet files into DIR (DIR/<stem>.<format> each) and
// writes a manifest (scene/batch_manifest.h) after every finished input.
// - Inputs are normalised, sorted and de-duplicated; shard i of N renders the
//   inputs at sorted positions k with k mod N == i (scene/batch_shard.h). The
//   shard comes from --shard, else from SLURM_ARRAY_TASK_ID/_COUNT, else from
//   JOB_COMPLETION_INDEX + CURVETRACE_SHARD_COUNT, else 0/1.
// - Each shard writes DIR/manifest-<i>-of-<N>.json (DIR/manifest.json unsharded)
//   so tasks sharing DIR never write the same file.
// - --resume skips an input when a manifest in DIR has an entry for it made with
//   the same options and every output exists and is newer than the input and
//   the files it depends on (a sheet's base scene).
// - --res sets a scene's film resolution, and a sheet's cell size.
// Exit status: 0 all rendered or up to date, 1 some input failed, 130 interrupted (143 by SIGTERM).

#include "cli/commands.h"

#include "cli/output_checks.h"
#include "cli/scene_jobs.h"
#include "image/image_hash.h"
#include "image/image_module.h"
#include "image/pending_files.h"
#include "render/interrupt.h"
#include "render/output.h"
#include "scene/batch_manifest.h"
#include "scene/batch_shard.h"
#include "scene/sheet_parser.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

namespace ct::cli {

namespace {

namespace fs = std::filesystem;

struct BatchCliOptions {
  std::vector<std::string> inputs;
  std::string outDir;
  int jobs = 1;
  int threads = 0;
  std::string shard;
  bool resume = false;
  std::optional<int> spp;
  std::string res;
  std::string formats = "png";
  std::string manifest;
  bool dryRun = false;
  bool quiet = false;
};

/// One input and what it becomes.
struct BatchItem {
  std::string input;
  bool sheet = false;
  std::vector<std::string> outputs;  ///< file names inside the output folder
};

std::vector<std::string> splitFormats(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string f;
  while (std::getline(in, f, ',')) {
    if (!f.empty() && f[0] == '.') f.erase(0, 1);
    if (f.empty()) continue;
    validateOutputPath("x." + f);
    if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
  }
  if (out.empty())
    throw std::invalid_argument("--format: expected a list such as png or png,exr, got '" + text +
                                "'");
  return out;
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

/// What the outputs depend on besides the input files: same key, same pixels.
std::string optionsKey(const BatchCliOptions& o, const std::vector<std::string>& formats) {
  std::string key = "spp=" + (o.spp ? std::to_string(*o.spp) : std::string("scene"));
  key += ";res=" + (o.res.empty() ? std::string("scene") : o.res);
  key += ";formats=";
  for (std::size_t i = 0; i < formats.size(); ++i) key += (i ? "," : "") + formats[i];
  key += ";version=" + curvetraceVersion();
  return key;
}

/// Every manifest in the folder (and the one this run writes), newest entry per input last.
std::map<std::string, ManifestEntry> previousEntries(const std::string& outDir,
                                                     const std::string& ownManifest) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(outDir, ec)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.rfind("manifest", 0) == 0 && e.path().extension() == ".json")
      files.push_back(e.path());
  }
  if (fs::is_regular_file(ownManifest, ec) &&
      std::find(files.begin(), files.end(), fs::path(ownManifest)) == files.end())
    files.emplace_back(ownManifest);
  std::sort(files.begin(), files.end());
  std::map<std::string, ManifestEntry> entries;
  for (const fs::path& f : files) {
    try {
      const BatchManifest m = parseManifest(readSceneText(f.string()), f.string());
      for (const ManifestEntry& e : m.entries) {
        if (e.status != "rendered" && e.status != "up-to-date") continue;
        auto it = entries.find(e.input);
        if (it == entries.end() || it->second.finished <= e.finished) entries[e.input] = e;
      }
    } catch (const std::exception& ex) {
      std::cerr << "curvetrace batch: warning: ignoring unreadable manifest " << f.string() << ": "
                << ex.what() << "\n";
    }
  }
  return entries;
}

/// Up to date: same options, same outputs, every output newer than every dependency.
bool upToDate(const BatchItem& item, const ManifestEntry& e, const std::string& key,
              const std::string& outDir) {
  if (e.options != key || e.outputs.size() != item.outputs.size()) return false;
  std::error_code ec;
  std::vector<std::string> deps = e.dependencies;
  deps.push_back(item.input);
  fs::file_time_type newestInput = fs::file_time_type::min();
  for (const std::string& d : deps) {
    const auto t = fs::last_write_time(d, ec);
    if (ec) return false;  // a dependency vanished: render again and find out
    newestInput = std::max(newestInput, t);
  }
  for (std::size_t i = 0; i < item.outputs.size(); ++i) {
    if (e.outputs[i].file != item.outputs[i]) return false;
    const auto t = fs::last_write_time(fs::path(outDir) / item.outputs[i], ec);
    if (ec || t < newestInput) return false;
  }
  return true;
}

/// The files' newest modification time as an image DateTime ("YYYY:MM:DD HH:MM:SS", UTC).
/// Without it OpenEXR stamps the time of writing, and two renders of the same input
/// would differ in their bytes; with it the files are reproducible.
std::string contentDate(const std::string& input, const std::vector<std::string>& dependencies) {
  std::error_code ec;
  auto newest = fs::last_write_time(input, ec);
  for (const std::string& d : dependencies) {
    const auto t = fs::last_write_time(d, ec);
    if (!ec) newest = std::max(newest, t);
  }
  const auto sys =
      std::chrono::time_point_cast<std::chrono::seconds>(std::chrono::file_clock::to_sys(newest));
  const std::time_t tt = std::chrono::system_clock::to_time_t(sys);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y:%m:%d %H:%M:%S", &tm);
  return buf;
}

ShardSpec chooseShard(const std::string& flag) {
  if (!flag.empty()) return parseShardSpec(flag);
  if (auto env = shardFromEnvironment([](const char* name) { return std::getenv(name); }))
    return *env;
  return {};
}

/// Renders one input into its outputs and fills the manifest entry.
void renderItem(const BatchItem& item, const BatchCliOptions& o, const std::string& outDir,
                int threads, ManifestEntry& entry) {
  throwIfImageModuleFailed();  // this input fails with the loader's message, before rendering
  std::vector<std::string> paths;
  for (const std::string& f : item.outputs) paths.push_back((fs::path(outDir) / f).string());
  std::optional<std::pair<int, int>> res;
  if (!o.res.empty()) res = parseResolutionOption(o.res, "--res");
  const auto start = std::chrono::steady_clock::now();
  bool interrupted = false;
  if (item.sheet) {
    SheetOverrides ov;
    if (o.spp) ov.spp = *o.spp;
    if (res) ov.cellWidth = res->first, ov.cellHeight = res->second;
    const SheetDesc sheet = loadSheet(item.input, ov);
    entry.dependencies.assign(sheet.dependencies.begin() + 1, sheet.dependencies.end());
    SheetRenderOptions ro;
    ro.threads = threads;
    ro.cancel = &interruptFlag();
    ro.metadata.emplace_back("DateTime", contentDate(item.input, entry.dependencies));
    interrupted = renderSheetTo(sheet, paths, ro).interrupted;
  } else {
    SceneDesc desc = loadScene(item.input);
    if (o.spp) desc.film.spp = *o.spp;
    if (res) desc.film.width = res->first, desc.film.height = res->second;
    for (const LightDesc& l : desc.lights)
      if (!l.file.empty()) entry.dependencies.push_back(l.file);
    checkOutputPaths(paths, sceneInputFiles(desc));
    const RenderedScene r = renderSceneDesc(desc, threads, item.input, &interruptFlag());
    interrupted = r.stats.interrupted;
    if (!interrupted) {
      OutputInfo info;
      info.isa = r.isa;
      auto meta = outputMetadata(desc, info);
      meta.emplace_back("DateTime", contentDate(item.input, entry.dependencies));
      for (const std::string& p : paths) {
        const std::string ext = fs::path(p).extension().string();
        const bool jpeg = ext == ".jpg" || ext == ".jpeg" || ext == ".JPG" || ext == ".JPEG";
        const Image image = isLinearOutput(p) ? filmToImage(r.film, desc.film)
                                              : filmToDisplayImage(r.film, desc.film, !jpeg);
        writeOutputImage(p, image, meta, desc.film.halfFloat);
      }
    }
  }
  if (interrupted) throw std::runtime_error("interrupted");
  entry.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The hash is of the pixels as stored, read back, so it can be checked against the files.
  for (std::size_t i = 0; i < paths.size(); ++i)
    entry.outputs.push_back(
        {item.outputs[i], formatImageHash(imagePixelHash(readImage(paths[i])))});
  entry.finished = utcNow();
  entry.status = "rendered";
}

int runBatch(const BatchCliOptions& o) {
  if (o.jobs < 1)
    throw std::invalid_argument("--jobs must be at least 1, got " + std::to_string(o.jobs));
  if (o.threads < 0)
    throw std::invalid_argument("--threads must be >= 0 (0 = all cores), got " +
                                std::to_string(o.threads));
  if (o.spp && (*o.spp <= 0 || *o.spp > kMaxFilmSpp))
    throw std::invalid_argument("--spp must be in 1.." + std::to_string(kMaxFilmSpp) + ", got " +
                                std::to_string(*o.spp));
  if (!o.res.empty()) parseResolutionOption(o.res, "--res");
  const std::vector<std::string> formats = splitFormats(o.formats);
  const ShardSpec shard = chooseShard(o.shard);
  const std::string key = optionsKey(o, formats);

  // Plan over ALL inputs (so every shard agrees on names), then take this shard's part.
  const std::vector<std::string> inputs = canonicalInputOrder(o.inputs);
  std::vector<BatchItem> all;
  std::map<std::string, std::string> owner;  // output name -> input
  for (const std::string& in : inputs) {
    BatchItem item;
    item.input = in;
    const std::string stem = fs::path(in).stem().string();
    for (const std::string& f : formats) {
      const std::string name = stem + "." + f;
      auto [it, fresh] = owner.emplace(name, in);
      if (!fresh)
        throw std::invalid_argument("inputs " + it->second + " and " + in + " would both write " +
                                    (fs::path(o.outDir) / name).string() + "; rename one of them");
      item.outputs.push_back(name);
    }
    all.push_back(std::move(item));
  }
  std::vector<BatchItem> mine;
  for (std::size_t k : shardPositions(all.size(), shard)) mine.push_back(all[k]);
  // Only this shard's inputs are opened, so a task never depends on files it does not render.
  for (BatchItem& item : mine) {
    try {
      item.sheet = isSheetFile(item.input);
    } catch (const SceneError&) {
      item.sheet = false;  // not JSON: the scene parser reports it as this input's failure
    }
  }

  const std::string manifestPath =
      !o.manifest.empty() ? o.manifest
      : shard.count == 1  ? (fs::path(o.outDir) / "manifest.json").string()
                          : (fs::path(o.outDir) / ("manifest-" + std::to_string(shard.index) +
                                                  "-of-" + std::to_string(shard.count) + ".json"))
                               .string();
  std::vector<ManifestEntry> entries(mine.size());
  std::vector<bool> todo(mine.size(), true);
  if (o.resume) {
    const auto previous = previousEntries(o.outDir, manifestPath);
    for (std::size_t i = 0; i < mine.size(); ++i) {
      auto it = previous.find(mine[i].input);
      if (it != previous.end() && upToDate(mine[i], it->second, key, o.outDir)) {
        entries[i] = it->second;
        entries[i].status = "up-to-date";
        todo[i] = false;
      }
    }
  }
  const std::size_t toRender = static_cast<std::size_t>(std::count(todo.begin(), todo.end(), true));
  // Rendering writes images (and reads them back for the manifest's hashes): load the image
  // module while the inputs are parsed and rendered. A dry run or an up-to-date shard needs none.
  const ImageModulePreload preload =
      !o.dryRun && toRender > 0 ? preloadImageModule() : ImageModulePreload();

  if (o.dryRun || !o.quiet) {
    std::printf("shard %d/%d: %zu of %zu inputs, %zu to render\n", shard.index, shard.count,
                mine.size(), all.size(), toRender);
  }
  if (o.dryRun) {
    for (std::size_t i = 0; i < mine.size(); ++i) {
      std::printf("%s %s ->", todo[i] ? "render" : "skip  ", mine[i].input.c_str());
      for (const std::string& f : mine[i].outputs) std::printf(" %s", f.c_str());
      std::printf("\n");
    }
    std::fflush(stdout);
    return 0;
  }

  // Neither the manifest nor an image may replace one of the inputs.
  checkOutputPath(manifestPath, inputs);
  for (const BatchItem& item : mine)
    for (const std::string& f : item.outputs)
      checkOutputPath((fs::path(o.outDir) / f).string(), inputs);
  std::error_code ec;
  fs::create_directories(o.outDir, ec);
  if (ec) throw std::runtime_error(o.outDir + ": cannot create the output folder: " + ec.message());
  for (std::size_t i = 0; i < mine.size(); ++i) {
    if (!todo[i]) continue;
    entries[i].input = mine[i].input;
    entries[i].kind = mine[i].sheet ? "sheet" : "scene";
    entries[i].options = key;
    entries[i].status = "pending";
  }

  BatchManifest manifest;
  manifest.version = curvetraceVersion();
  manifest.shardIndex = shard.index;
  manifest.shardCount = shard.count;
  manifest.options = key;
  std::mutex mutex;
  auto writeManifest = [&] {
    manifest.entries.clear();
    for (const ManifestEntry& e : entries)
      if (e.status != "pending") manifest.entries.push_back(e);
    writeFileAtomically(manifestPath, manifestToJson(manifest), "manifest");
  };
  writeManifest();

  installInterruptHandlers();
  struct Restore {
    ~Restore() { removeInterruptHandlers(); }
  } restore;
  std::vector<std::size_t> work;
  for (std::size_t i = 0; i < mine.size(); ++i)
    if (todo[i]) work.push_back(i);
  const int total = o.threads > 0 ? o.threads : availableCores();
  const int concurrent = static_cast<int>(std::min<std::size_t>(
      static_cast<std::size_t>(o.jobs), std::max<std::size_t>(1, work.size())));
  const int threadsEach = std::max(1, total / concurrent);
  std::size_t done = 0;
  int failed = 0;
  runConcurrently(work.size(), concurrent, [&](std::size_t w) {
    const std::size_t i = work[w];
    if (interruptFlag().load()) return;
    ManifestEntry entry = entries[i];
    try {
      renderItem(mine[i], o, o.outDir, threadsEach, entry);
    } catch (const std::exception& e) {
      entry.status = "failed";
      entry.error = e.what();
      entry.outputs.clear();
      entry.finished = utcNow();
    }
    const std::lock_guard<std::mutex> lock(mutex);
    entries[i] = entry;
    ++done;
    if (entry.status == "failed") {
      ++failed;
      std::cerr << "curvetrace batch: " << entry.input << ": " << entry.error << "\n";
    } else if (!o.quiet) {
      std::printf("[%zu/%zu] %s -> %zu file%s in %.3f s\n", done, work.size(), entry.input.c_str(),
                  entry.outputs.size(), entry.outputs.size() == 1 ? "" : "s", entry.seconds);
      std::fflush(stdout);
    }
    writeManifest();
  });
  writeManifest();
  if (!o.quiet) std::printf("wrote %s\n", manifestPath.c_str());
  if (interruptFlag().load()) {
    std::cerr << "curvetrace batch: interrupted; rerun with --resume to finish\n";
    return interruptExitStatus();
  }
  return failed > 0 ? 1 : 0;
}

}  // namespace

void registerBatchCommand(CLI::App& app, Action& action) {
  auto opts = std::make_shared<BatchCliOptions>();
  auto* cmd = app.add_subcommand(
      "batch", "Render many scenes and sheets into a folder, with a manifest; shardable");
  cmd->add_option("inputs", opts->inputs, "Scene or sheet files (JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out-dir", opts->outDir, "Folder for the images and the manifest")->required();
  cmd->add_option("--jobs", opts->jobs,
                  "Inputs rendered at once (default 1); threads are shared out between them");
  cmd->add_option("--threads", opts->threads,
                  "Threads in total (default: all cores this process may use)");
  cmd->add_option(
      "--shard", opts->shard,
      "Render only part i/N (0-based) of the sorted inputs; default from SLURM_ARRAY_TASK_ID/"
      "SLURM_ARRAY_TASK_COUNT or JOB_COMPLETION_INDEX/CURVETRACE_SHARD_COUNT");
  cmd->add_flag("--resume", opts->resume,
                "Skip inputs whose outputs are up to date (per the manifests in --out-dir)");
  cmd->add_option("--spp", opts->spp, "Samples per pixel for every input");
  cmd->add_option("--res", opts->res, "Resolution WIDTHxHEIGHT for scenes, cell size for sheets");
  cmd->add_option("--format", opts->formats,
                  "Output formats, comma-separated (default png; e.g. png,exr)");
  cmd->add_option(
      "--manifest", opts->manifest,
      "Manifest file (default <out-dir>/manifest.json, or manifest-<i>-of-<N>.json for a shard)");
  cmd->add_flag("--dry-run", opts->dryRun,
                "Print what this shard would render and skip, render nothing");
  cmd->add_flag("-q,--quiet", opts->quiet, "Print only errors");
  cmd->callback([opts, &action] { action = [opts] { return runBatch(*opts); }; });
}

}  // namespace ct::cli
