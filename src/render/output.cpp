#include "render/output.h"

#include "render/colormap.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#ifndef CT_VERSION
#define CT_VERSION "unknown"
#endif

namespace ct {

namespace fs = std::filesystem;

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

const char* integratorName(const IntegratorDesc& d) {
  switch (d.type) {
    case IntegratorDesc::Type::Path: return "path";
    case IntegratorDesc::Type::Ao: return "ao";
    case IntegratorDesc::Type::Debug:
      switch (d.debug) {
        case IntegratorDesc::Debug::Normal: return "debug:normal";
        case IntegratorDesc::Debug::CurveId: return "debug:curve_id";
        case IntegratorDesc::Debug::T: return "debug:t";
        case IntegratorDesc::Debug::Speed: return "debug:speed";
        case IntegratorDesc::Debug::Curvature: return "debug:curvature";
      }
  }
  return "unknown";
}

}  // namespace

std::string curvetraceVersion() { return CT_VERSION; }

float tonemapValue(float x, Tonemap tonemap) {
  if (!(x > 0.0f)) return 0.0f;  // also maps NaN to 0
  if (tonemap == Tonemap::Filmic) {
    // Narkowicz 2015: x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14).
    x = x * (2.51f * x + 0.03f) / (x * (2.43f * x + 0.59f) + 0.14f);
  }
  return std::min(x, 1.0f);
}

Image filmToImage(const Film& film, const FilmDesc& desc) {
  Image img;
  img.width = film.width();
  img.height = film.height();
  img.channels = {"R", "G", "B", "A"};
  for (Aov a : desc.aovs) {
    switch (a) {
      case Aov::Depth: img.channels.push_back("Z"); break;
      case Aov::Normal: img.channels.insert(img.channels.end(), {"N.X", "N.Y", "N.Z"}); break;
      case Aov::Albedo: img.channels.insert(img.channels.end(), {"albedo.R", "albedo.G", "albedo.B"}); break;
      case Aov::CurveId: img.channels.push_back("curve_id"); break;
      case Aov::CurveParam: img.channels.push_back("t"); break;
      case Aov::Variance:
        img.channels.insert(img.channels.end(), {"variance.R", "variance.G", "variance.B"});
        break;
    }
  }
  const std::size_t nc = img.channels.size();
  img.pixels.resize(static_cast<std::size_t>(img.width) * img.height * nc);
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const PixelValue& p = film.at(x, y);
      float* out = &img.pixels[(static_cast<std::size_t>(y) * img.width + x) * nc];
      int c = 0;
      out[c++] = p.color.x;
      out[c++] = p.color.y;
      out[c++] = p.color.z;
      out[c++] = desc.transparent ? p.alpha : 1.0f;  // an opaque film is opaque everywhere
      for (Aov a : desc.aovs) {
        switch (a) {
          case Aov::Depth: out[c++] = p.depth; break;
          case Aov::Normal: for (int k = 0; k < 3; ++k) out[c++] = p.normal[k]; break;
          case Aov::Albedo: for (int k = 0; k < 3; ++k) out[c++] = p.albedo[k]; break;
          case Aov::CurveId: out[c++] = p.curveId; break;
          case Aov::CurveParam: out[c++] = p.curveParam; break;
          case Aov::Variance: for (int k = 0; k < 3; ++k) out[c++] = p.variance[k]; break;
        }
      }
    }
  }
  return img;
}

Image filmToDisplayImage(const Film& film, const FilmDesc& desc, bool withAlpha) {
  const bool alpha = desc.transparent && withAlpha;
  Image img;
  img.width = film.width();
  img.height = film.height();
  img.channels = alpha ? std::vector<std::string>{"R", "G", "B", "A"} : std::vector<std::string>{"R", "G", "B"};
  const std::size_t nc = img.channels.size();
  img.pixels.resize(static_cast<std::size_t>(img.width) * img.height * nc);
  const float scale = static_cast<float>(std::exp2(desc.exposure));
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const PixelValue& p = film.at(x, y);
      glm::vec3 c = p.color;
      // The film holds colour premultiplied by coverage; PNG wants straight alpha.
      if (alpha && p.alpha > 0.0f) c /= p.alpha;
      float* out = &img.pixels[(static_cast<std::size_t>(y) * img.width + x) * nc];
      for (int k = 0; k < 3; ++k) out[k] = linearToSrgb(tonemapValue(c[k] * scale, desc.tonemap));
      if (alpha) out[3] = std::clamp(p.alpha, 0.0f, 1.0f);
    }
  }
  return img;
}

std::vector<std::pair<std::string, std::string>> outputMetadata(const SceneDesc& desc, const OutputInfo& info) {
  std::vector<std::pair<std::string, std::string>> m{
      {"curvetrace:scene", desc.file},
      {"curvetrace:spp", std::to_string(desc.film.spp)},
      {"curvetrace:seed", std::to_string(desc.film.seed)},
      {"curvetrace:version", curvetraceVersion()},
      {"curvetrace:embree_isa", info.isa},
      {"curvetrace:resolution", std::to_string(desc.film.width) + "x" + std::to_string(desc.film.height)},
      {"curvetrace:integrator", integratorName(desc.integrator)},
      {"Software", "curvetrace " + curvetraceVersion()},
  };
  if (info.partial) m.emplace_back("curvetrace:partial", "true");
  return m;
}

void validateOutputPath(const std::string& path) {
  const std::string ext = lowerExtension(path);
  for (const char* ok : {".exr", ".png", ".tif", ".tiff", ".jpg", ".jpeg"}) {
    if (ext == ok) return;
  }
  throw std::invalid_argument(path + ": unsupported output format '" + ext + "' (use .exr, .png, .jpg or .tif)");
}

void writeFilm(const std::string& path, const Film& film, const SceneDesc& desc, const OutputInfo& info) {
  const std::string ext = lowerExtension(path);
  WriteOptions options;
  options.halfFloat = desc.film.halfFloat;
  options.metadata = outputMetadata(desc, info);
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) throw ImageError(path + ": cannot create folder " + parent.string() + ": " + ec.message());
  }
  if (ext == ".exr") {
    writeImage(path, filmToImage(film, desc.film), options);
  } else if (ext == ".png" || ext == ".tif" || ext == ".tiff") {
    writeImage(path, filmToDisplayImage(film, desc.film), options);
  } else if (ext == ".jpg" || ext == ".jpeg") {
    writeImage(path, filmToDisplayImage(film, desc.film, false), options);
  } else {
    validateOutputPath(path);  // throws
  }
}

}  // namespace ct
