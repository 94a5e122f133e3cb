// SPDX-License-Identifier: Apache-2.0
#include "io/exr_file.h"

#include <algorithm>
#include <cerrno>
#include <array>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>
#include <thread>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfMatrixAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>
#include <fmt/format.h>

#include "base/atomic_file.h"
#include "base/exr_header_check.h"
#include "io/camera_header.h"
#include "shadecast/base/error.h"
#include "io/image_formats.h"
#include "shadecast/scene/render_settings.h"

namespace shadecast {
namespace {

constexpr std::string_view attribute_prefix = "shadecast:";

// OpenEXR's codec for each lossless one shadecast names (shadecast/io/image.h).
constexpr std::array<std::pair<ExrCompression, Imf::Compression>, 5> codecs = {{
    {ExrCompression::none, Imf::NO_COMPRESSION},
    {ExrCompression::rle, Imf::RLE_COMPRESSION},
    {ExrCompression::zips, Imf::ZIPS_COMPRESSION},
    {ExrCompression::zip, Imf::ZIP_COMPRESSION},
    {ExrCompression::piz, Imf::PIZ_COMPRESSION},
}};

Imf::Compression codec_of(const std::string& name, const std::string& path) {
  const std::optional<ExrCompression> named = value_named<ExrCompression>(name);
  for (const auto& [n, c] : codecs)
    if (named == n) return c;
  throw std::invalid_argument(fmt::format("{}: unknown EXR compression \"{}\"", path, name));
}

std::string codec_name(Imf::Compression c) {
  for (const auto& [n, codec] : codecs)
    if (c == codec) return name_of(n);
  return "other";  // a lossy codec: another renderer's file
}

Imf::PixelType pixel_type(ChannelType t) { return t == ChannelType::uint32 ? Imf::UINT : Imf::FLOAT; }

// OpenEXR's output onto a CheckedFile: positions rather than a stream (the writer
// seeks back to fill in the line offset table). A failed write is kept by the
// CheckedFile and thrown once OpenEXR has finished.
class CheckedStream final : public Imf::OStream {
 public:
  CheckedStream(CheckedFile& file, const std::string& tmp) : Imf::OStream(tmp.c_str()), file_(file) {}
  void write(const char c[], int n) override {
    file_.write_at(c, size_t(n), pos_);
    pos_ += uint64_t(n);
  }
  uint64_t tellp() override { return pos_; }
  void seekp(uint64_t pos) override { pos_ = pos; }

 private:
  CheckedFile& file_;
  uint64_t pos_ = 0;
};

// OpenEXR's threads compress (or decompress) the chunks while the calling thread hands
// them to the file; with no compression there is nothing to share. OpenEXR's pool has
// no threads until setGlobalThreadCount (a file's own count only sizes its line
// buffers: before, zip and piz ran on the calling thread alone), so it is started here,
// once, on the first compressed file or pixel read: a process that writes `none` or
// reads only headers (`--skip-existing`) starts no thread for it. One per core: the
// write follows the frame, so TBB's threads are idle by then, and the calling thread
// only copies finished chunks into the CheckedFile.
int exr_threads(const std::string& compression) {
  if (compression == name_of(ExrCompression::none)) return 0;
  static const int threads = [] {
    const int n = int(std::max(1u, std::thread::hardware_concurrency()));
    if (Imf::globalThreadCount() < n) Imf::setGlobalThreadCount(n);
    return n;
  }();
  return threads;
}

// OpenEXR's slices onto an image's words wherever they lie (io/image_view.h): each
// channel's own stride, rows `width` pixels apart. OpenEXR reads through them when it
// writes and writes through them when it reads (the cast is its API's: Slice takes a
// non-const base).
Imf::FrameBuffer slices(const ImageView& view, const Imath::Box2i& window) {
  Imf::FrameBuffer fb;
  const std::vector<ImageChannel>& channels = view.header.channels;
  for (size_t c = 0; c < channels.size(); ++c) {
    const size_t stride = view.words[c].stride * sizeof(uint32_t);
    fb.insert(channels[c].name, Imf::Slice::Make(pixel_type(channels[c].type), const_cast<unsigned char*>(view.words[c].first),
                                                 window, stride, stride * size_t(view.header.width)));
  }
  return fb;
}

// Every check of a header that comes before a pixel is allocated from it.
void check_header(const Imf::Header& h, const std::string& path) {
  const Imath::Box2i d = h.displayWindow(), w = h.dataWindow();
  if (d.min.x != 0 || d.min.y != 0)
    throw InputError(fmt::format("{}: its display window does not start at (0, 0)", path));
  const int64_t full_w = int64_t(d.max.x) + 1, full_h = int64_t(d.max.y) + 1;
  if (full_w < 1 || full_h < 1 || full_w > max_image_side || full_h > max_image_side)
    throw InputError(fmt::format("{}: a display window of {} x {} (shadecast images are 1 to {} pixels a side)", path,
                                 full_w, full_h, max_image_side));
  if (w.min.x < 0 || w.min.y < 0 || w.max.x > d.max.x || w.max.y > d.max.y || w.max.x < w.min.x || w.max.y < w.min.y)
    throw InputError(fmt::format("{}: its data window [{}, {}] x [{}, {}] is not inside its display window", path,
                                 w.min.x, w.max.x, w.min.y, w.max.y));
}

}  // namespace

bool has_exr_magic(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  return in.gcount() == 4 && std::memcmp(magic, "\x76\x2f\x31\x01", 4) == 0;
}

namespace {
// Before OpenEXR reads a byte: the file opens, starts with the magic number, and its
// header lies inside it (base/exr_header_check.h: OpenEXR allocates each attribute's
// declared size before it reads it).
void require_exr(const std::string& path) {
  if (std::ifstream(path, std::ios::binary).fail())
    throw InputError(fmt::format("{}: cannot read image: {}", path, std::strerror(errno)));
  if (!has_exr_magic(path)) throw InputError(fmt::format("{}: not an OpenEXR image (no EXR magic number)", path));
  if (const std::string why = exr_header_refusal(path); !why.empty())
    throw InputError(fmt::format("{}: {}", path, why));
}

// Runs `read` on a file that passed require_exr, OpenEXR's exceptions (Iex) turned into
// one InputError naming the file.
template <class Read>
auto read_checked(const std::string& path, Read read) {
  require_exr(path);
  try {
    return read();
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: cannot read the EXR: {}", path, e.what()));
  }
}
Imath::M44f to_imath(const std::array<float, 16>& m) {
  return {m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8], m[9], m[10], m[11], m[12], m[13], m[14], m[15]};
}

std::array<float, 16> from_imath(const Imath::M44f& m) {
  std::array<float, 16> a;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a[size_t(4 * r + c)] = m[r][c];
  return a;
}
}  // namespace

void write_exr(const std::string& path, const Image& image) {
  if (image.words.size() != image.pixels() * image.channels.size())
    throw std::invalid_argument(fmt::format("{}: write_exr: the pixels do not fit the header", path));
  write_exr(path, view_of(image));
}

void write_exr(const std::string& path, const ImageView& view) {
  const Image& image = view.header;
  if (view.words.size() != image.channels.size())
    throw std::invalid_argument(fmt::format("{}: write_exr: the channels do not fit the header", path));
  const Imath::Box2i display({0, 0}, {image.full_width - 1, image.full_height - 1});
  const Imath::Box2i data({image.x0, image.y0}, {image.x0 + image.width - 1, image.y0 + image.height - 1});
  Imf::Header header(display, data);
  header.compression() = codec_of(image.compression, path);
  for (const ImageChannel& c : image.channels) header.channels().insert(c.name, Imf::Channel(pixel_type(c.type)));
  for (const ImageAttribute& a : image.attributes) header.insert(a.name, Imf::StringAttribute(a.value));
  for (const ImageMatrix& m : image.matrices) header.insert(m.name, Imf::M44fAttribute(to_imath(m.m)));
  const Imf::FrameBuffer fb = slices(view, data);
  write_atomically(path, [&](const std::string& tmp) {
    CheckedFile file(tmp, path);
    try {
      CheckedStream stream(file, tmp);
      Imf::OutputFile out(stream, header, exr_threads(image.compression));
      out.setFrameBuffer(fb);
      out.writePixels(image.height);
    } catch (const std::exception& e) {
      file.close_or_throw();  // the system's reason first: a full disk explains OpenEXR's error too
      throw std::runtime_error(fmt::format("{}: cannot encode the image: {}", path, e.what()));
    }
    file.close_or_throw();
  });
}

Image read_exr(const std::string& path, bool pixels) {
  return read_checked(path, [&] {
    Imf::InputFile in(path.c_str(), pixels ? exr_threads("zip") : 0);
    const Imf::Header& h = in.header();
    check_header(h, path);
    Image image;
    image.full_width = h.displayWindow().max.x + 1;
    image.full_height = h.displayWindow().max.y + 1;
    const Imath::Box2i w = h.dataWindow();
    image.x0 = w.min.x;
    image.y0 = w.min.y;
    image.width = w.max.x - w.min.x + 1;
    image.height = w.max.y - w.min.y + 1;
    image.compression = codec_name(h.compression());
    for (auto c = h.channels().begin(); c != h.channels().end(); ++c) {
      const Imf::Channel& ch = c.channel();
      if ((ch.type != Imf::FLOAT && ch.type != Imf::UINT) || ch.xSampling != 1 || ch.ySampling != 1)
        throw InputError(fmt::format("{}: channel {} is {}, not float or uint32 (not a shadecast image)", path,
                                     c.name(), ch.type == Imf::HALF ? "half" : "subsampled"));
      image.channels.push_back({c.name(), ch.type == Imf::UINT ? ChannelType::uint32 : ChannelType::float32});
    }
    for (auto a = h.begin(); a != h.end(); ++a)
      if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&a.attribute());
          s && std::string_view(a.name()).starts_with(attribute_prefix))
        image.attributes.push_back({a.name(), s->value()});
    for (const char* name : camera_matrix_names)
      if (const auto* m = h.findTypedAttribute<Imf::M44fAttribute>(name)) image.matrices.push_back({name, from_imath(m->value())});
    if (pixels) {
      if (!in.isComplete()) throw InputError(fmt::format("{}: incomplete: a chunk of its pixels is missing", path));
      image.words.resize(image.pixels() * image.channels.size());
      in.setFrameBuffer(slices(view_of(image), w));
      in.readPixels(w.min.y, w.max.y);
    }
    return image;
  });
}

ImageFile read_exr_rgba(const std::string& path) {
  return read_checked(path, [&] {
    Imf::InputFile in(path.c_str(), exr_threads("zip"));
    const Imf::Header& h = in.header();
    const Imath::Box2i w = h.dataWindow();
    const int64_t width = int64_t(w.max.x) - w.min.x + 1, height = int64_t(w.max.y) - w.min.y + 1;
    if (width < 1 || height < 1 || width > max_image_side || height > max_image_side)
      throw InputError(fmt::format("{}: a data window of {} x {} (at most {} pixels a side)", path, width, height,
                                   max_image_side));
    ImageFile f;
    f.width = int(width);
    f.height = int(height);
    f.format = "openexr";
    f.is_float = true;
    std::vector<std::string> names;
    for (auto c = h.channels().begin(); c != h.channels().end(); ++c) names.push_back(c.name());
    f.channels = int(names.size());
    if (f.channels < 3) return f;
    // R, G, B (and A) by name, else the first three (or four) in the file's order.
    std::array<std::string, 4> use;
    const auto named = [&](const char* n) { return std::find(names.begin(), names.end(), n) != names.end(); };
    if (named("R") && named("G") && named("B")) use = {"R", "G", "B", named("A") ? "A" : ""};
    else use = {names[0], names[1], names[2], names.size() >= 4 ? names[3] : ""};
    f.has_alpha = !use[3].empty();
    const Imf::Channel* r = h.channels().findChannel(use[0]);
    f.bits = r && r->type == Imf::HALF ? 16 : 32;
    f.rgba.assign(size_t(f.width) * size_t(f.height) * 4, 1.0f);
    Imf::FrameBuffer fb;
    for (size_t c = 0; c < 4; ++c)
      if (!use[c].empty())
        fb.insert(use[c], Imf::Slice::Make(Imf::FLOAT, f.rgba.data() + c, w, 4 * sizeof(float),
                                           4 * sizeof(float) * size_t(f.width), 1, 1, c == 3 ? 1.0 : 0.0));
    in.setFrameBuffer(fb);
    in.readPixels(w.min.y, w.max.y);
    return f;
  });
}

}  // namespace shadecast
