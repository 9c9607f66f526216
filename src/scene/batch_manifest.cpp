#include "scene/batch_manifest.h"

#include "scene/json_document.h"
#include "scene/json_reader.h"

namespace ct {

namespace {

using json::Json;
using json::Node;
using json::ObjectReader;

}  // namespace

std::string manifestToJson(const BatchManifest& m) {
  Json root = Json::object();
  root["curvetrace_version"] = m.version;
  root["shard"] = Json{{"index", m.shardIndex}, {"count", m.shardCount}};
  root["options"] = m.options;
  Json entries = Json::array();
  for (const ManifestEntry& e : m.entries) {
    Json outputs = Json::array();
    for (const ManifestOutput& o : e.outputs)
      outputs.push_back(Json{{"file", o.file}, {"hash", o.hash}});
    Json j = Json::object();
    j["input"] = e.input;
    j["kind"] = e.kind;
    j["status"] = e.status;
    j["outputs"] = std::move(outputs);
    j["dependencies"] = e.dependencies;
    j["options"] = e.options;
    j["seconds"] = e.seconds;
    j["finished"] = e.finished;
    j["error"] = e.error;
    entries.push_back(std::move(j));
  }
  root["entries"] = std::move(entries);
  return root.dump(2) + "\n";
}

BatchManifest parseManifest(const std::string& text, const std::string& path) {
  const json::Document doc(text, path);
  const Node root(doc, doc.root(), "");
  const ObjectReader r(root, {"curvetrace_version", "shard", "options", "entries"},
                       "a batch manifest");
  BatchManifest m;
  m.version = r.string("curvetrace_version", "");
  m.options = r.string("options", "");
  if (auto s = r.get("shard")) {
    const ObjectReader sr(*s, {"index", "count"}, "the shard");
    m.shardCount = static_cast<int>(sr.integer("count", 1, 1, 1'000'000));
    m.shardIndex = static_cast<int>(sr.integer("index", 0, 0, m.shardCount - 1));
  }
  const Node entries = r.require("entries");
  entries.requireArray();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const ObjectReader er(entries.at(i),
                          {"input", "kind", "status", "outputs", "dependencies", "options",
                           "seconds", "finished", "error"},
                          "a manifest entry");
    ManifestEntry e;
    e.input = er.require("input").string();
    e.kind = er.string("kind", "scene");
    e.status = er.string("status", "");
    e.options = er.string("options", "");
    e.seconds = er.number("seconds", 0.0, 0.0);
    e.finished = er.string("finished", "");
    e.error = er.string("error", "");
    if (auto outs = er.get("outputs")) {
      outs->requireArray();
      for (std::size_t k = 0; k < outs->size(); ++k) {
        const ObjectReader orr(outs->at(k), {"file", "hash"}, "a manifest output");
        e.outputs.push_back({orr.require("file").string(), orr.string("hash", "")});
      }
    }
    if (auto deps = er.get("dependencies")) {
      deps->requireArray();
      for (std::size_t k = 0; k < deps->size(); ++k) e.dependencies.push_back(deps->at(k).string());
    }
    m.entries.push_back(std::move(e));
  }
  return m;
}

}  // namespace ct
