// Everything that calls OpenImageIO, behind the table of image_backend.h. Built as the
// module curvetrace_oiio.so (CT_IMAGE_MODULE=ON) or linked into ct_image (OFF). It uses no
// other project code, so the module needs nothing from the program that loads it.

#include "image/image_backend.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>

namespace ct {

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string oiioError(const std::string& own) {
  std::string msg = own;
  const std::string global = OIIO::geterror();
  if (msg.empty()) msg = global;
  while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
  return msg.empty() ? "unknown error" : msg;
}

void writeImageFile(const std::string& tempPath, const std::string& path, const Image& image,
                    const WriteOptions& options, const CreateFileStep& createFile) {
  const int nc = image.channelCount();
  const std::string ext = lowerExtension(path);
  const bool isExr = ext == ".exr";

  // Display formats take the first 3 or 4 channels (1 or 2 for grey images).
  const int outChannels = isExr ? nc : std::min(nc, 4);
  OIIO::ImageSpec spec(image.width, image.height, outChannels,
                       isExr ? (options.halfFloat ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT)
                             : OIIO::TypeDesc::UINT8);
  spec.channelnames.assign(image.channels.begin(), image.channels.begin() + outChannels);
  spec.alpha_channel = -1;
  spec.z_channel = -1;
  for (int c = 0; c < outChannels; ++c) {
    if (spec.channelnames[c] == "A") spec.alpha_channel = c;
    if (spec.channelnames[c] == "Z") spec.z_channel = c;
  }
  if (isExr) spec.attribute("compression", "zip");
  // Values are written as given: without this, OIIO would divide colour by alpha for PNG.
  if (!isExr) spec.attribute("oiio:UnassociatedAlpha", 1);
  for (const auto& [key, value] : options.metadata) spec.attribute(key, value);

  std::unique_ptr<OIIO::ImageOutput> out;
  createFile([&] {
    out = OIIO::ImageOutput::create(tempPath);
    if (!out)
      throw ImageError(path + ": no image writer for extension '" + ext + "': " + oiioError(""));
    if (!out->open(tempPath, spec)) {
      throw ImageError(path + ": cannot open for writing: " + oiioError(out->geterror()));
    }
  });
  // Strides pick the first outChannels of each interleaved pixel.
  const OIIO::stride_t xstride = static_cast<OIIO::stride_t>(nc * sizeof(float));
  const bool ok = out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data(), xstride);
  const std::string writeErr = ok ? "" : out->geterror();
  const bool closed = out->close();
  if (!ok || !closed) {
    throw ImageError(path + ": write failed: " + oiioError(ok ? out->geterror() : writeErr));
  }
}

Image readImageFile(const std::string& path, std::uint64_t maxValues) {
  // Ask for stored values: no multiplication of colour by alpha on PNG/TIFF input.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) throw ImageError(path + ": cannot read image: " + oiioError(""));
  const OIIO::ImageSpec& spec = in->spec();
  Image image;
  image.width = spec.width;
  image.height = spec.height;
  const int nc = spec.nchannels;
  if (image.width <= 0 || image.height <= 0 || nc <= 0)
    throw ImageError(path + ": image has no pixels");
  // The header alone decides the allocation below: refuse absurd sizes with a message
  // instead of failing to allocate (or being killed for) terabytes.
  const std::uint64_t values = static_cast<std::uint64_t>(image.width) *
                               static_cast<std::uint64_t>(image.height) *
                               static_cast<std::uint64_t>(nc);
  if (values > maxValues) {
    throw ImageError(path + ": image too large to read: " + std::to_string(image.width) + "x" +
                     std::to_string(image.height) + " with " + std::to_string(nc) +
                     " channels (at most " + std::to_string(maxValues) + " values)");
  }
  // Scanline EXR codecs decode blocks of up to 32 rows at once (PIZ, PXR24, B44), and OIIO
  // converts in such blocks too, so a very wide image costs 32 rows of memory even when it
  // claims a single row: refuse rows that wide as well.
  constexpr std::uint64_t kRowsPerBlock = 32;
  const std::uint64_t rowValues =
      static_cast<std::uint64_t>(image.width) * static_cast<std::uint64_t>(nc);
  if (rowValues * kRowsPerBlock > maxValues) {
    throw ImageError(path + ": image rows too wide to read: " + std::to_string(image.width) + "x" +
                     std::to_string(image.height) + " with " + std::to_string(nc) +
                     " channels (at most " + std::to_string(maxValues / kRowsPerBlock) +
                     " values per row)");
  }
  image.channels.resize(nc);
  for (int c = 0; c < nc; ++c) {
    image.channels[c] =
        c < static_cast<int>(spec.channelnames.size()) && !spec.channelnames[c].empty()
            ? spec.channelnames[c]
            : "channel" + std::to_string(c);
  }
  image.pixels.assign(static_cast<std::size_t>(image.width) * image.height * nc, 0.0f);
  const bool ok = in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, image.pixels.data());
  // Truncated files can report success per scanline but leave an error behind.
  if (!ok || in->has_error()) {
    throw ImageError(
        path + ": cannot read pixels (truncated or corrupt file?): " + oiioError(in->geterror()));
  }
  in->close();
  return image;
}

std::string readAttribute(const std::string& path, const std::string& name) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw ImageError(path + ": cannot read image: " + oiioError(""));
  std::string value(in->spec().get_string_attribute(name));
  in->close();
  return value;
}

Image resize(const Image& src, int width, int height) {
  OIIO::ImageSpec spec(src.width, src.height, src.channelCount(), OIIO::TypeDesc::FLOAT);
  spec.channelnames = src.channels;
  // Wrap the caller's pixels without copying; OIIO only reads them.
  const OIIO::ImageBuf in(spec, const_cast<float*>(src.pixels.data()));
  const OIIO::ROI roi(0, width, 0, height, 0, 1, 0, src.channelCount());
  OIIO::ImageBuf out = OIIO::ImageBufAlgo::resize(in, "", 0.0f, roi);
  if (out.has_error())
    throw ImageError("resize to " + std::to_string(width) + "x" + std::to_string(height) +
                     " failed: " + out.geterror());
  Image r;
  r.width = width;
  r.height = height;
  r.channels = src.channels;
  r.pixels.assign(static_cast<std::size_t>(width) * height * src.channels.size(), 0.0f);
  out.get_pixels(roi, OIIO::TypeDesc::FLOAT, r.pixels.data());
  return r;
}

TextInk measureText(const std::string& text, int size, const std::string& font) {
  const OIIO::ROI box = OIIO::ImageBufAlgo::text_size(text, size, font);
  if (!box.defined())
    throw ImageError("cannot measure text with font " + font + ": " + OIIO::geterror());
  return {box.xbegin, box.xend, box.ybegin, box.yend};
}

std::vector<float> renderTextCoverage(int width, int height, const std::vector<TextPiece>& pieces,
                                      const std::string& font) {
  OIIO::ImageBuf coverage(OIIO::ImageSpec(width, height, 1, OIIO::TypeDesc::FLOAT));
  OIIO::ImageBufAlgo::zero(coverage);
  const float white = 1.0f;
  for (const TextPiece& p : pieces) {
    if (!OIIO::ImageBufAlgo::render_text(coverage, p.x, p.y, p.text, p.size, font,
                                         OIIO::cspan<float>(&white, 1)))
      throw ImageError("cannot render text with font " + font + ": " + coverage.geterror());
  }
  std::vector<float> values(static_cast<std::size_t>(width) * height);
  coverage.get_pixels(OIIO::ROI(0, width, 0, height, 0, 1, 0, 1), OIIO::TypeDesc::FLOAT,
                      values.data());
  return values;
}

ImageBackend makeBackend() {
  ImageBackend b;
  b.version = kImageBackendVersion;
  b.size = sizeof(ImageBackend);
  b.writeImage = writeImageFile;
  b.readImage = readImageFile;
  b.readAttribute = readAttribute;
  b.resizeImage = resize;
  b.measureText = measureText;
  b.renderTextCoverage = renderTextCoverage;
  return b;
}

}  // namespace

}  // namespace ct

// The module is compiled with hidden visibility (src/image/CMakeLists.txt): this is the
// only symbol it exports.
extern "C" __attribute__((visibility("default"))) const ct::ImageBackend*
curvetrace_image_backend() {
  static const ct::ImageBackend backend = ct::makeBackend();
  return &backend;
}
