// Image comparisons of the denoise benchmark (tests/raytrace/image_compare.h): relative MSE,
// SSIM, and the --compare and --compare-corrected modes with their error maps and splits by
// material.
#include "tests/raytrace/image_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "core/error.h"
#include "raytrace/display.h"
#include "raytrace/image_io.h"

namespace ph::raytrace {

namespace fs = std::filesystem;

// Relative MSE (Rousselle et al. 2011): (x − r)² / (r² + 0.01), over pixels and channels.
double RelativeMse(const std::vector<Color>& x, const std::vector<Color>& r) {
  double s = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const double d = x[i][c] - r[i][c];
      s += d * d / (r[i][c] * r[i][c] + 0.01);
    }
  }
  return s / (3 * x.size());
}

// SSIM (Wang et al. 2004, eq. 13) of the display-referred images (neutral curve + sRGB), an
// 11×11 Gaussian window of σ 1.5 px, averaged over pixels and channels.
double Ssim(const std::vector<Color>& x, const std::vector<Color>& r, int w, int h) {
  auto display = [](const std::vector<Color>& img, int c) {
    std::vector<float> v(img.size());
    for (size_t i = 0; i < img.size(); ++i)
      v[i] = SrgbEncode(NeutralToneCurve(Max(img[i], Color(0)))[c]);
    return v;
  };
  float g[11];
  float gs = 0;
  for (int i = 0; i < 11; ++i)
    gs += g[i] = std::exp(-(i - 5) * (i - 5) / (2 * 1.5f * 1.5f));
  for (float& v : g)
    v /= gs;
  constexpr double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
  double total = 0;
  for (int c = 0; c < 3; ++c) {
    const auto a = display(x, c), b = display(r, c);
    for (int y = 5; y < h - 5; ++y) {
      for (int px = 5; px < w - 5; ++px) {
        double ma = 0, mb = 0, aa = 0, bb = 0, ab = 0;
        for (int dy = -5; dy <= 5; ++dy) {
          for (int dx = -5; dx <= 5; ++dx) {
            const double k = g[dx + 5] * g[dy + 5];
            const size_t i = static_cast<size_t>(y + dy) * w + px + dx;
            ma += k * a[i];
            mb += k * b[i];
            aa += k * a[i] * a[i];
            bb += k * b[i] * b[i];
            ab += k * a[i] * b[i];
          }
        }
        const double va = aa - ma * ma, vb = bb - mb * mb, cov = ab - ma * mb;
        total += (2 * ma * mb + c1) * (2 * cov + c2) / ((ma * ma + mb * mb + c1) * (va + vb + c2));
      }
    }
  }
  return total / (3.0 * (w - 10) * (h - 10));
}

// A film from the layers of a frame's EXR (raytrace/image_io.h): the raw beauty, variance,
// albedo, normal and depth; coverage 1 where something was hit and `spp` samples a pixel.
Film ReadFrame(const std::string& path, int spp) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw Error("cannot open " + path);
  const OIIO::ImageSpec spec = in->spec();
  std::vector<float> px(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data()))
    throw Error("cannot read " + path);
  Film film(spec.width, spec.height);
  auto channel = [&](const char* name) {
    const int c = spec.channelindex(name);
    if (c < 0) throw Error(path + ": no channel " + name);
    return c;
  };
  const bool denoised = spec.channelindex("raw.R") >= 0;
  const int b = channel(denoised ? "raw.R" : "R"), v = channel("variance.R"),
            a = channel("albedo.R"), nx = channel("N.X"), z = channel("depth.Z");
  for (size_t i = 0; i < film.beauty.size(); ++i) {
    const float* p = &px[i * spec.nchannels];
    film.beauty[i] = Color(p[b], p[b + 1], p[b + 2]);
    film.variance[i] = Color(p[v], p[v + 1], p[v + 2]);
    film.albedo[i] = Color(p[a], p[a + 1], p[a + 2]);
    film.normal[i] = Vec3(p[nx], p[nx + 1], p[nx + 2]);
    film.depth[i] = p[z];
    film.coverage[i] = p[z] > 0 ? 1.0f : 0.0f;
    film.sample_count[i] = static_cast<float>(spp);
  }
  return film;
}

bool IsRawArgument(const std::string& arg) {
  return arg.size() > 4 && arg.substr(arg.size() - 4) == ":raw";
}

std::vector<Color> ReadImage(const std::string& arg, int* width, int* height) {
  if (!IsRawArgument(arg)) return ReadRgb(arg, width, height);
  Film film = ReadFrame(arg.substr(0, arg.size() - 4), 1);
  *width = film.width;
  *height = film.height;
  return std::move(film.beauty);
}

namespace {

// A log-scaled grey map of per-pixel errors e (1e-5 black .. 1e-1 white) as a PNG.
void WriteErrorMap(const std::string& path, const std::vector<double>& e, int w, int h) {
  std::vector<double> box(e.size(), 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double sum = 0;
      int n = 0;
      for (int qy = std::max(0, y - 1); qy <= std::min(h - 1, y + 1); ++qy) {
        for (int qx = std::max(0, x - 1); qx <= std::min(w - 1, x + 1); ++qx, ++n)
          sum += e[static_cast<size_t>(qy) * w + qx];
      }
      box[static_cast<size_t>(y) * w + x] = sum / n;
    }
  }
  std::vector<uint8_t> rgb(e.size() * 3);
  for (size_t i = 0; i < e.size(); ++i) {
    const double t = std::clamp((std::log10(std::max(box[i], 1e-12)) + 5) / 4, 0.0, 1.0);
    rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = static_cast<uint8_t>(std::lround(255 * t));
  }
  WritePng(path, w, h, rgb);
}

std::vector<char> g_geometric_edge;

// The materials of a frame (its id.material), or empty; also fills g_geometric_edge.
std::vector<float> ReadMaterials(const std::string& path, int w, int h) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw Error("cannot open " + path);
  const OIIO::ImageSpec spec = in->spec();
  const int c = spec.channelindex("id.material");
  if (c < 0 || spec.width != w || spec.height != h)
    throw Error(path + ": no id.material of the references' size");
  std::vector<float> px(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data()))
    throw Error("cannot read " + path);
  std::vector<float> m(static_cast<size_t>(w) * h);
  for (size_t i = 0; i < m.size(); ++i)
    m[i] = px[i * spec.nchannels + c];
  // Geometric edges: a 3×3 neighbour whose normal turns by more than ~25° or whose depth
  // differs by more than 1%.
  const int nx = spec.channelindex("N.X"), z = spec.channelindex("depth.Z");
  g_geometric_edge.assign(m.size(), 0);
  if (nx >= 0 && z >= 0) {
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const size_t p = static_cast<size_t>(y) * w + x;
        const float* a = &px[p * spec.nchannels];
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int qx = std::clamp(x + dx, 0, w - 1), qy = std::clamp(y + dy, 0, h - 1);
            const float* b = &px[(static_cast<size_t>(qy) * w + qx) * spec.nchannels];
            const float dot = a[nx] * b[nx] + a[nx + 1] * b[nx + 1] + a[nx + 2] * b[nx + 2];
            if (dot < 0.9f || std::abs(a[z] - b[z]) > 0.01f * a[z]) g_geometric_edge[p] = 1;
          }
        }
      }
    }
  }
  return m;
}

}  // namespace

// relMSE and SSIM of each image against the first.
int Compare(int argc, char** argv) {
  int width = 0, height = 0;
  const std::vector<Color> ref = ReadRgb(argv[2], &width, &height);
  std::printf("%-60s %11s %8s\n", "image", "relMSE", "SSIM");
  for (int i = 3; i < argc; ++i) {
    int w = 0, h = 0;
    const std::vector<Color> img = ReadImage(argv[i], &w, &h);
    if (w != width || h != height) {
      std::fprintf(stderr, "%s: %dx%d, the reference is %dx%d\n", argv[i], w, h, width, height);
      return 1;
    }
    std::printf("%-60s %11.3e %8.4f\n", argv[i], RelativeMse(img, ref),
                Ssim(img, ref, width, height));
  }
  return 0;
}

// The same against two independent references R1, R2 of one frame, with each image's error
// corrected for the references' own noise: against their mean R = (R1 + R2) / 2,
// E[(x − R)²] = E[(x − μ)²] + Var R, and (R1 − R2)² / 4 is an unbiased estimate of Var R, so
// relMSE_corrected = Σ [(x − R)² − (R1 − R2)² / 4] / (R² + 0.01) / (3 N). The line "reference
// noise" is the subtracted term; SSIM is against R (uncorrected).
int CompareCorrected(int argc, char** argv) {
  int w = 0, h = 0, w2 = 0, h2 = 0;
  const std::vector<Color> r1 = ReadRgb(argv[2], &w, &h), r2 = ReadRgb(argv[3], &w2, &h2);
  if (w != w2 || h != h2) {
    std::fprintf(stderr, "the references differ in size\n");
    return 1;
  }
  std::vector<Color> ref(r1.size());
  double noise = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    ref[i] = 0.5f * (r1[i] + r2[i]);
    for (int c = 0; c < 3; ++c) {
      const double d = r1[i][c] - r2[i][c];
      noise += d * d / 4 / (ref[i][c] * ref[i][c] + 0.01);
    }
  }
  noise /= 3.0 * ref.size();
  std::printf("reference noise (subtracted) %11.3e; R1 vs R2 relMSE %11.3e\n", noise,
              RelativeMse(r1, r2));
  const char* map_dir = std::getenv("PH_ERROR_MAP");
  const char* materials_path = std::getenv("PH_MATERIALS");
  std::vector<float> material;
  if (materials_path) material = ReadMaterials(materials_path, w, h);
  // Per pixel: the references' noise term (R1 − R2)² / 4 / (R² + 0.01), channels summed.
  std::vector<double> ref_noise(ref.size(), 0);
  for (size_t i = 0; i < ref.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const double d = r1[i][c] - r2[i][c];
      ref_noise[i] += d * d / 4 / (ref[i][c] * ref[i][c] + 0.01);
    }
  }
  if (map_dir) {
    std::vector<double> e(ref_noise);
    for (double& v : e)
      v /= 3;
    WriteErrorMap((fs::path(map_dir) / "ref_noise.png").string(), e, w, h);
  }
  if (!material.empty()) {
    std::printf("materials (pixels):");
    std::vector<int> count(64, 0);
    for (const float m : material)
      ++count[std::clamp(static_cast<int>(m) + 1, 0, 63)];
    for (int m = 0; m < 64; ++m) {
      if (count[m]) std::printf(" %d:%d", m - 1, count[m]);
    }
    std::printf("\n");
  }
  std::printf("%-60s %11s %11s %8s\n", "image", "relMSE", "corrected", "SSIM");
  for (int i = 4; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool raw = IsRawArgument(arg);
    int iw = 0, ih = 0;
    const std::vector<Color> img = ReadImage(arg, &iw, &ih);
    if (iw != w || ih != h) {
      std::fprintf(stderr, "%s: %dx%d, the references are %dx%d\n", argv[i], iw, ih, w, h);
      return 1;
    }
    const double e = RelativeMse(img, ref);
    std::printf("%-60s %11.3e %11.3e %8.4f\n", argv[i], e, e - noise, Ssim(img, ref, w, h));
    std::vector<double> err(ref.size(), 0);
    for (size_t p = 0; p < ref.size(); ++p) {
      for (int c = 0; c < 3; ++c) {
        const double d = img[p][c] - ref[p][c];
        err[p] += d * d / (ref[p][c] * ref[p][c] + 0.01);
      }
    }
    if (map_dir && std::getenv("PH_DIFF_MAP")) {
      // The error less the first image's (the references' noise cancels), box-averaged over
      // 5×5: red where this image is worse, green where better, full at ±1e-2.
      static std::vector<double> first;
      if (first.empty()) first = err;
      std::vector<uint8_t> rgb(3 * ref.size(), 0);
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          double sum = 0;
          int cnt = 0;
          for (int qy = std::max(0, y - 2); qy <= std::min(h - 1, y + 2); ++qy) {
            for (int qx = std::max(0, x - 2); qx <= std::min(w - 1, x + 2); ++qx, ++cnt) {
              const size_t q = static_cast<size_t>(qy) * w + qx;
              sum += (err[q] - first[q]) / 3;
            }
          }
          const double d = sum / cnt;
          const double t = std::clamp(std::sqrt(std::abs(d) / 1e-2), 0.0, 1.0);
          const size_t p = static_cast<size_t>(y) * w + x;
          rgb[3 * p + (d > 0 ? 0 : 1)] = static_cast<uint8_t>(std::lround(255 * t));
        }
      }
      const std::string stem = fs::path(arg).stem();
      WritePng((fs::path(map_dir) / (stem + "_diff.png")).string(), w, h, rgb);
    }
    if (map_dir) {
      std::vector<double> m(err);
      for (double& v : m)
        v /= 3;
      const std::string stem = fs::path(arg.substr(0, raw ? arg.size() - 4 : arg.size())).stem();
      WriteErrorMap((fs::path(map_dir) / (stem + (raw ? "_raw" : "") + "_err.png")).string(), m, w,
                    h);
    }
    if (!material.empty()) {
      // The corrected error by material and on the pixels beside another material.
      std::vector<double> by(64, 0);
      double edge = 0, geo = 0;
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          const size_t p = static_cast<size_t>(y) * w + x;
          const double c = (err[p] - ref_noise[p]) / (3.0 * ref.size());
          by[std::clamp(static_cast<int>(material[p]) + 1, 0, 63)] += c;
          bool beside = false;
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
              const int qx = std::clamp(x + dx, 0, w - 1), qy = std::clamp(y + dy, 0, h - 1);
              beside |= material[static_cast<size_t>(qy) * w + qx] != material[p];
            }
          }
          if (beside) edge += c;
          if (g_geometric_edge[p]) geo += c;
        }
      }
      std::printf("  by material:");
      for (int m = 0; m < 64; ++m) {
        if (by[m] != 0) std::printf(" %d:%.2e", m - 1, by[m]);
      }
      std::printf(" edge %.2e geometric %.2e\n", edge, geo);
    }
  }
  return 0;
}

}  // namespace ph::raytrace
