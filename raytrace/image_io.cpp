// EXR and PNG output through OpenImageIO, written to a temporary name and renamed.
#include "raytrace/image_io.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <string_view>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"

namespace ph::raytrace {
namespace {

// Encodes the image in memory and writes the bytes ourselves: OpenImageIO's PNG writer was
// seen to close a truncated file on a full disk without an error, whereas our write checks
// every byte reached the file before the rename.
void WriteThenRename(const std::string& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc data_type,
                     const void* data) {
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  auto out = OIIO::ImageOutput::create(path, &proxy);
  if (!out) throw Error(SourceLocation{path}, "no image writer: " + OIIO::geterror());
  if (!out->supports("ioproxy") || !out->set_ioproxy(&proxy))
    throw Error(SourceLocation{path}, "the image writer cannot encode in memory");
  if (!out->open(path, spec) || !out->write_image(data_type, data) || !out->close())
    throw Error(SourceLocation{path}, "cannot encode the image: " + out->geterror());
  WriteFileAtomically(path,
                      std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

// OpenEXR stores matrices for row vectors (p' = p M): the transpose of ours.
void SetMatrix(OIIO::ImageSpec* spec, const char* name, const float m[16]) {
  float t[16];
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j)
      t[4 * j + i] = m[4 * i + j];
  }
  spec->attribute(name, OIIO::TypeMatrix44, t);
}

}  // namespace

void WriteExr(const std::string& path, const Film& film, const ExrMetadata& meta) {
  // With a denoised beauty, R, G, B is the denoised one and raw.R/G/B the path tracer's.
  const bool denoised = film.denoised.size() == film.beauty.size();
  const bool variance = film.variance.size() == film.beauty.size();
  const bool visibility = film.visibility.size() == film.beauty.size();
  const bool samples = meta.sample_counts && film.sample_count.size() == film.beauty.size();
  const int nc =
      12 + (variance ? 3 : 0) + (visibility ? 1 : 0) + (denoised ? 3 : 0) + (samples ? 1 : 0);
  OIIO::ImageSpec spec(film.width, film.height, nc, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"R",   "G",   "B",   "albedo.R", "albedo.G",  "albedo.B",
                       "N.X", "N.Y", "N.Z", "depth.Z",  "id.object", "id.material"};
  auto& names = spec.channelnames;
  if (variance) names.insert(names.end(), {"variance.R", "variance.G", "variance.B"});
  if (visibility) names.push_back("visibility.Y");
  if (denoised) names.insert(names.end(), {"raw.R", "raw.G", "raw.B"});
  if (samples) names.push_back("samples.Y");
  spec.channelformats.assign(nc, OIIO::TypeDesc::FLOAT);
  for (int c = 0; c < 3; ++c)
    spec.channelformats[c] = OIIO::TypeDesc::HALF;
  if (denoised) {
    const int raw = nc - 3 - (samples ? 1 : 0);
    for (int c = raw; c < raw + 3; ++c)
      spec.channelformats[c] = OIIO::TypeDesc::HALF;
  }
  spec.attribute("compression", "zip");
  // Rec.709 primaries, D65 white: red, green, blue, white (x, y).
  const float chroma[8] = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};
  spec.attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8), chroma);
  // 24 → 24/1; NTSC rates such as 23.976 → 24000/1001.
  const double f = meta.frames_per_second;
  int fps[2] = {static_cast<int>(std::lround(f)), 1};
  if (std::abs(f - fps[0]) > 1e-3) {
    fps[0] = static_cast<int>(std::lround(f * 1.001)) * 1000;
    fps[1] = 1001;
    if (std::abs(fps[0] / 1001.0 - f) > 1e-3) {
      fps[0] = static_cast<int>(std::lround(f * 1000));
      fps[1] = 1000;
    }
  }
  spec.attribute("FramesPerSecond", OIIO::TypeRational, fps);
  if (meta.camera) {
    float m[16];
    meta.camera->WorldToCamera(m);
    SetMatrix(&spec, "worldToCamera", m);
    meta.camera->WorldToNdc(m);
    SetMatrix(&spec, "worldToNDC", m);
  }
  spec.attribute("pianohands:spp", meta.spp);
  spec.attribute("pianohands:seed", static_cast<int>(meta.seed));
  spec.attribute("pianohands:version", meta.version);
  if (meta.reproducible) {
    spec.attribute("DateTime", "");  // OpenImageIO writes the current time as capDate otherwise
  } else {
    spec.attribute("pianohands:renderTimeSeconds", static_cast<float>(meta.render_seconds));
  }
  if (meta.frame > 0) {
    spec.attribute("pianohands:frame", meta.frame);
    spec.attribute("pianohands:timeSeconds", OIIO::TypeDesc::DOUBLE, &meta.time_s);
  }
  for (const auto& [name, value] : meta.attributes)
    spec.attribute("pianohands:" + name, value);
  spec.attribute("pianohands:nonFiniteSamples", static_cast<int>(meta.non_finite));
  if (samples) {
    double total = 0;
    for (const float n : film.sample_count)
      total += n;
    spec.attribute("pianohands:meanSpp", static_cast<float>(total / film.sample_count.size()));
  }

  std::vector<float> data(static_cast<size_t>(film.width) * film.height * nc);
  for (size_t i = 0; i < film.beauty.size(); ++i) {
    float* px = &data[i * nc];
    // Half overflows at 65504; clamp so no Inf reaches the file.
    const Color& rgb = denoised ? film.denoised[i] : film.beauty[i];
    for (int c = 0; c < 3; ++c)
      px[c] = std::min(rgb[c], 65000.0f);
    for (int c = 0; c < 3; ++c)
      px[3 + c] = film.albedo[i][c];
    for (int c = 0; c < 3; ++c)
      px[6 + c] = film.normal[i][c];
    px[9] = film.depth[i];
    px[10] = film.object_id[i];
    px[11] = film.material_id[i];
    int k = 12;
    if (variance) {
      for (int c = 0; c < 3; ++c)
        px[k++] = film.variance[i][c];
    }
    if (visibility) px[k++] = film.visibility[i];
    if (denoised) {
      for (int c = 0; c < 3; ++c)
        px[k++] = std::min(film.beauty[i][c], 65000.0f);
    }
    if (samples) px[k++] = film.sample_count[i];
  }
  WriteThenRename(path, spec, OIIO::TypeDesc::FLOAT, data.data());
}

namespace {

// The buffers of WriteFilmBuffers: a name prefix per buffer and its channels.
struct FilmBuffer {
  const char* name;
  std::vector<Color> Film::*color = nullptr;
  std::vector<float> Film::*scalar = nullptr;
  const char* channels = "RGB";
};

const FilmBuffer kFilmBuffers[] = {
    {"", &Film::beauty},
    {"even.", &Film::beauty_even},
    {"odd.", &Film::beauty_odd},
    {"variance.", &Film::variance},
    {"albedo.", &Film::albedo},
    {"N.", &Film::normal, nullptr, "XYZ"},
    {"depth.", nullptr, &Film::depth, "Z"},
    {"id.object", nullptr, &Film::object_id, ""},
    {"id.material", nullptr, &Film::material_id, ""},
    {"spp.", nullptr, &Film::sample_count, "Y"},
    {"coverage.", nullptr, &Film::coverage, "Y"},
    {"visibility.", nullptr, &Film::visibility, "Y"},
};

// The channel names of a buffer: prefix + each channel letter, or the prefix alone.
std::vector<std::string> ChannelNames(const FilmBuffer& b) {
  std::vector<std::string> names;
  if (!*b.channels) return {b.name};
  for (const char* c = b.channels; *c; ++c)
    names.push_back(std::string(b.name) + *c);
  return names;
}

}  // namespace

void WriteFilmBuffers(const std::string& path, const Film& film) {
  const size_t n = static_cast<size_t>(film.width) * film.height;
  std::vector<std::string> names;
  std::vector<std::pair<const FilmBuffer*, int>> src;  // each channel's buffer and component
  for (const FilmBuffer& b : kFilmBuffers) {
    const auto ch = ChannelNames(b);
    if ((b.color && (film.*b.color).size() == n) || (b.scalar && (film.*b.scalar).size() == n)) {
      for (size_t c = 0; c < ch.size(); ++c) {
        names.push_back(ch[c]);
        src.emplace_back(&b, static_cast<int>(c));
      }
    }
  }
  const int nc = static_cast<int>(names.size());
  OIIO::ImageSpec spec(film.width, film.height, nc, OIIO::TypeDesc::FLOAT);
  spec.channelnames = names;
  spec.attribute("compression", "zip");
  std::vector<float> data(n * nc);
  for (int c = 0; c < nc; ++c) {
    const auto [b, k] = src[c];
    for (size_t i = 0; i < n; ++i)
      data[i * nc + c] = b->color ? (film.*b->color)[i][k] : (film.*b->scalar)[i];
  }
  WriteThenRename(path, spec, OIIO::TypeDesc::FLOAT, data.data());
}

Film ReadFilmBuffers(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw Error(SourceLocation{path}, "cannot read the film: " + OIIO::geterror());
  const OIIO::ImageSpec spec = in->spec();
  const int nc = spec.nchannels;
  std::vector<float> px(static_cast<size_t>(spec.width) * spec.height * nc);
  if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, px.data()))
    throw Error(SourceLocation{path}, "cannot read the film: " + in->geterror());
  Film film(spec.width, spec.height);
  const size_t n = film.beauty.size();
  for (const FilmBuffer& b : kFilmBuffers) {
    const auto ch = ChannelNames(b);
    std::vector<int> idx;
    for (const auto& name : ch)
      idx.push_back(spec.channelindex(name));
    const bool present = std::all_of(idx.begin(), idx.end(), [](int i) { return i >= 0; });
    if (!present) {
      if (b.color == &Film::beauty || b.color == &Film::albedo || b.color == &Film::normal ||
          b.scalar == &Film::depth)
        throw Error(SourceLocation{path}, "not a film: no channel " + ch[0]);
      if (b.color) (film.*b.color).clear();
      if (b.scalar) (film.*b.scalar).clear();
      continue;
    }
    if (b.color) {
      auto& v = film.*b.color;
      v.resize(n);
      for (size_t i = 0; i < n; ++i)
        v[i] = Color(px[i * nc + idx[0]], px[i * nc + idx[1]], px[i * nc + idx[2]]);
    } else {
      auto& v = film.*b.scalar;
      v.resize(n);
      for (size_t i = 0; i < n; ++i)
        v[i] = px[i * nc + idx[0]];
    }
  }
  return film;
}

void WriteRgbExr(const std::string& path, int width, int height, const std::vector<Color>& rgb) {
  if (rgb.size() != static_cast<size_t>(width) * height) {
    throw Error(SourceLocation{path}, "EXR data does not match its size");
  }
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::HALF);
  spec.attribute("compression", "zip");
  WriteThenRename(path, spec, OIIO::TypeDesc::FLOAT, rgb.data());
}

void WritePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb) {
  if (rgb.size() != static_cast<size_t>(width) * height * 3) {
    throw Error(SourceLocation{path}, "PNG data does not match its size");
  }
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  WriteThenRename(path, spec, OIIO::TypeDesc::UINT8, rgb.data());
}

std::vector<Color> ReadRgb(const std::string& path, int* width, int* height) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw Error(SourceLocation{path}, "cannot read the image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  const int nc = spec.nchannels;
  std::vector<float> px(static_cast<size_t>(spec.width) * spec.height * nc);
  if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, px.data())) {
    throw Error(SourceLocation{path}, "cannot read the image: " + in->geterror());
  }
  *width = spec.width;
  *height = spec.height;
  const int r = std::max(0, spec.channelindex("R")), g = std::max(0, spec.channelindex("G")),
            b = std::max(0, spec.channelindex("B"));
  std::vector<Color> out(static_cast<size_t>(spec.width) * spec.height);
  for (size_t i = 0; i < out.size(); ++i) {
    out[i] = {px[i * nc + r], px[i * nc + (nc > 1 ? g : r)], px[i * nc + (nc > 2 ? b : r)]};
  }
  return out;
}

}  // namespace ph::raytrace
