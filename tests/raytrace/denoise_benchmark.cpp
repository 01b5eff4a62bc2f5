// Measures raw, adaptive and denoised renders of the denoiser scene against a high-spp
// reference: relative MSE, SSIM and CPU time, and the denoiser's time on a 1920×1080 film.
// Usage: raytrace_denoise_benchmark [--size W H] [--ref-spp N] [--out DIR]
//        raytrace_denoise_benchmark --compare REFERENCE.exr IMAGE.exr... (the R, G, B of each
//        EXR, e.g. frames of `pianohands render`, against the reference's; IMAGE.exr:raw reads
//        a denoised frame's raw.R, G, B)
//        raytrace_denoise_benchmark --compare-corrected REF1.exr REF2.exr IMAGE.exr... (the same
//        against two independent references, the error also corrected for their noise)
//        raytrace_denoise_benchmark --denoise-film FILM.exr OUT.exr (a film written by
//        `pianohands render` with PH_FILM_BUFFERS=1, raytrace::WriteFilmBuffers, denoised again
//        with Tuned()'s options on one thread, as OUT.exr, and the denoiser's CPU time: the
//        denoiser measured without the render)
//        raytrace_denoise_benchmark --denoise-exr FRAME.exr SPP OUT (a frame's raw beauty and
//        AOVs denoised by the à-trous passes with the default options and no spatial variance
//        and with FewSampleDenoiseOptions, as OUT_before/after.png, and the CPU time of each)
// Diagnostics (environment): PH_BY_MATERIAL=1 splits each relMSE by material and gives the
// share of the pixels beside a change of material ("edge"; with --compare-corrected, corrected
// for the references' noise, the materials read from PH_MATERIALS=FRAME.exr's id.material);
// PH_ERROR_MAP=DIR writes, with --compare-corrected, each image's per-pixel relative squared
// error (x − R)² / (R² + 0.01) (mean of the channels, 3×3 box mean) as DIR/STEM_err.png on a
// log scale from 1e-5 (black) to 1e-1 (white), and the references' own noise as ref_noise.png,
// and with PH_DIFF_MAP=1 each image's error less the first image's as DIR/STEM_diff.png (the
// references' noise cancels; red: worse, green: better); with PH_MATERIALS the split also
// gives the "geometric" edges (a neighbour's normal turns > 25° or depth differs > 1%);
// PH_STAGES=1 measures the denoiser's stages alone and the half buffers' statistics,
// PH_HI_ALBEDO=1 with it the denoiser on 1024-spp AOVs (the most that prefiltering the features
// could give); PH_HALVES=independent renders the raw runs as two independently seeded films of half
// the samples, whose means are the half buffers; PH_ADAPTIVE="min_spp target max_spp" replaces the
// adaptive runs' allocation; PH_DN, PH_REG and PH_VIS (see Tuned) the denoiser's options; with
// --denoise-film, PH_STAGES=1 also writes the stages alone and PH_AOVS_FROM=FRAME.exr takes the
// albedo, normal, depth and visibility from another frame (e.g. a 1024-spp render);
// --dump-row IMAGE.exr Y X0 X1 prints every channel of a row's pixels;
// PH_DN_ADAPTIVE adds runs whose adaptive sampling follows the denoiser's own error
// (DenoisedRelativeErrors; see its use below).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "core/error.h"
#include "raytrace/denoise_atrous.h"
#include "raytrace/denoise_regression.h"
#include "raytrace/denoiser.h"
#include "raytrace/display.h"
#include "raytrace/image_io.h"
#include "raytrace/render.h"
#include "tests/raytrace/image_compare.h"
#include "tests/raytrace/test_scenes.h"

namespace ph::raytrace {
namespace {

namespace fs = std::filesystem;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// CPU seconds (user + system, all threads) of this process since `since`: the machine is
// shared, so wall time is not the render's cost.
double CpuSeconds(std::clock_t since) {
  return static_cast<double>(std::clock() - since) / CLOCKS_PER_SEC;
}

struct Setup {
  int width = 320, height = 240, ref_spp = 8192;
  fs::path out = "denoise_benchmark";
  bool quick = false;    // only raw 64 spp and adaptive 0.10, raw and denoised
  bool hd_only = false;  // only the denoiser's time on a 1920×1080 film
};

RenderOptions Options(const Setup& s, int spp) {
  RenderOptions o;
  o.width = s.width;
  o.height = s.height;
  o.spp = spp;
  o.seed = 7;
  o.threads = 2;
  return o;
}

// The material ids of the film, for the error by material (-1: background).
std::vector<float> g_material;
const Scene* g_scene = nullptr;
const Camera* g_camera = nullptr;

void Report(const char* name, const std::vector<Color>& img, const std::vector<Color>& ref,
            const Setup& s, double seconds, double mean_spp) {
  std::printf("%-34s %8.1f %9.3f %11.3e %8.4f", name, mean_spp, seconds, RelativeMse(img, ref),
              Ssim(img, ref, s.width, s.height));
  // The share of each material in the total squared relative error.
  if (std::getenv("PH_BY_MATERIAL")) {
    double by[8] = {};
    for (size_t i = 0; i < img.size(); ++i) {
      for (int c = 0; c < 3; ++c) {
        const double d = img[i][c] - ref[i][c];
        by[static_cast<int>(g_material[i]) + 1] += d * d / (ref[i][c] * ref[i][c] + 0.01);
      }
    }
    for (const double b : by)
      std::printf(" %.2e", b / (3 * img.size()));
    // Pixels whose 3×3 neighbourhood holds another material: silhouettes and contacts.
    double edge = 0;
    for (int y = 0; y < s.height; ++y) {
      for (int x = 0; x < s.width; ++x) {
        const size_t i = static_cast<size_t>(y) * s.width + x;
        bool beside = false;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int qx = std::clamp(x + dx, 0, s.width - 1);
            const int qy = std::clamp(y + dy, 0, s.height - 1);
            beside |= g_material[static_cast<size_t>(qy) * s.width + qx] != g_material[i];
          }
        }
        for (int c = 0; beside && c < 3; ++c) {
          const double d = img[i][c] - ref[i][c];
          edge += d * d / (ref[i][c] * ref[i][c] + 0.01);
        }
      }
    }
    std::printf(" edge %.2e", edge / (3 * img.size()));
  }
  std::printf("\n");
  std::fflush(stdout);
}

// The denoiser's options, overridable for tuning: PH_DN="levels sigma_l sigma_n sigma_z sigma_a".
DenoiseOptions Tuned() {
  DenoiseOptions d;
  if (const char* e = std::getenv("PH_DN")) {
    std::sscanf(e, "%d %f %f %f %f %f", &d.levels, &d.sigma_luminance, &d.sigma_normal,
                &d.sigma_depth, &d.sigma_albedo, &d.firefly_sigma);
  }
  // PH_REG="radius stride bandwidth tolerance ridge blend_radius"
  if (const char* e = std::getenv("PH_REG")) {
    std::sscanf(e, "%d %d %f %f %f %d", &d.regression_radius, &d.regression_stride,
                &d.regression_bandwidth, &d.regression_tolerance, &d.regression_ridge,
                &d.blend_radius);
  }
  // PH_VIS="on radius range": the visibility feature's options.
  if (const char* e = std::getenv("PH_VIS")) {
    int on = 1;
    std::sscanf(e, "%d %d %f", &on, &d.visibility_radius, &d.visibility_range);
    d.visibility_feature = on != 0;
  }
  return d;
}

// The à-trous passes and the regression guided by them, each run on the two half buffers
// alone as Denoise does and the two outputs averaged (the stages before the blend).
struct HalfStages {
  std::vector<Color> atrous, regression;
};
HalfStages StagesOnHalves(const Film& film, const std::vector<denoise::Guide>& guide,
                          const DenoiseOptions& o, int threads) {
  HalfStages out{std::vector<Color>(film.beauty.size(), Color(0)),
                 std::vector<Color>(film.beauty.size(), Color(0))};
  for (const auto* half : {&film.beauty_even, &film.beauty_odd}) {
    // A half has half the samples: twice the variance of the beauty's mean.
    denoise::Demodulated d = denoise::Demodulate(guide, *half, film.variance, 2);
    denoise::ClampFireflies(film, guide, o.firefly_sigma, threads, &d);
    const auto clamped = d.c;
    denoise::AtrousFilter(film, guide, o, threads, &d);
    const auto r = denoise::RegressionFilter(film, guide, clamped, d, o, threads);
    for (size_t i = 0; i < out.atrous.size(); ++i) {
      out.atrous[i] += 0.5f * d.c[i] * guide[i].demod;
      out.regression[i] += 0.5f * r[i] * guide[i].demod;
    }
  }
  return out;
}

// The stages of the denoiser one by one on `film` (PH_STAGES set): à-trous on the full
// beauty, à-trous and regression on each half (averaged), and the per-pixel oracle of the two.
void Stages(const Film& film, const std::vector<Color>& ref, const Setup& s) {
  DenoiseOptions o = Tuned();
  const auto guide = denoise::MakeGuides(film);
  // The half buffers against the variance AOV (summed over pixels and channels): halves of
  // independent samples give E[(A − B)²/4] = the variance of the beauty, and the beauty's
  // error against the reference says how much of the variance is left.
  double half_diff = 0, var = 0, err = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const double d = film.beauty_even[i][c] - film.beauty_odd[i][c];
      const double e = film.beauty[i][c] - ref[i][c];
      half_diff += d * d / 4;
      var += film.variance[i][c];
      err += e * e;
    }
  }
  std::printf(
      "  halves: sum (A-B)^2/4 / sum variance %.3f, sum (beauty-ref)^2 / sum variance %.3f\n",
      half_diff / var, err / var);
  DenoiseOptions full = o;
  full.regression = false;
  Report("  stage: a-trous on the full beauty", Denoise(film, full), ref, s, 0, 0);
  const auto [at, re] = StagesOnHalves(film, guide, o, 2);
  std::vector<Color> oracle(at.size());
  for (size_t i = 0; i < at.size(); ++i) {
    const Color da = at[i] - ref[i], dr = re[i] - ref[i];
    oracle[i] = Dot(da, da) < Dot(dr, dr) ? at[i] : re[i];
  }
  Report("  stage: a-trous on halves", at, ref, s, 0, 0);
  Report("  stage: regression on halves", re, ref, s, 0, 0);
  Report("  stage: per-pixel oracle of the two", oracle, ref, s, 0, 0);
  if (g_scene && std::getenv("PH_HI_ALBEDO")) {
    RenderOptions ho = Options(s, 1024);
    ho.path.max_depth = 2;
    const Film hi = Render(*g_scene, *g_camera, ho);
    Film f = film;
    f.albedo = hi.albedo;
    f.normal = hi.normal;
    f.depth = hi.depth;
    f.coverage = hi.coverage;
    f.visibility = hi.visibility;
    Report("  stage: denoised with 1024-spp AOVs", Denoise(f, o), ref, s, 0, 0);
    auto out = Denoise(film, o);
    const auto g_lo = denoise::MakeGuides(film), g_hi = denoise::MakeGuides(f);
    for (size_t i = 0; i < out.size(); ++i)
      out[i] = out[i] * g_hi[i].demod / g_lo[i].demod;
    Report("  stage: remodulated by 1024-spp AOVs", out, ref, s, 0, 0);
  }
}

// The denoiser without the visibility feature (the film's visibility AOV left out), to
// measure what the feature gives.
void ReportWithoutVisibility(const char* name, Film film, const std::vector<Color>& ref,
                             const Setup& s, double mean_spp) {
  film.visibility.clear();
  const std::clock_t cpu = std::clock();
  const auto out = Denoise(film, Tuned());  // as with DenoiseOptions::visibility_feature false
  Report(name, out, ref, s, CpuSeconds(cpu), mean_spp);
}

void WritePreview(const Setup& s, const std::string& name, const std::vector<Color>& img) {
  const DisplayTransform display(DisplayOptions{});
  WritePng((s.out / (name + ".png")).string(), s.width, s.height,
           display.Apply(img, s.width, s.height));
  WriteRgbExr((s.out / (name + ".exr")).string(), s.width, s.height, img);
}

// Two films of spp / 2 samples with independent seeds as one of spp whose half buffers are
// their beauties: halves that are independent, which the even and odd samples of one
// Owen-scrambled sequence are not (consecutive samples are stratified against each other).
Film RenderIndependentHalves(const Scene& scene, const Camera& camera, const Setup& s, int spp,
                             RenderStats* stats) {
  RenderOptions oa = Options(s, std::max(1, spp / 2)), ob = oa;
  ob.seed = oa.seed + 1;
  const Film a = Render(scene, camera, oa, stats), b = Render(scene, camera, ob, stats);
  Film film = a;
  for (size_t i = 0; i < film.beauty.size(); ++i) {
    film.beauty[i] = 0.5f * (a.beauty[i] + b.beauty[i]);
    film.beauty_even[i] = a.beauty[i];
    film.beauty_odd[i] = b.beauty[i];
    film.variance[i] = 0.25f * (a.variance[i] + b.variance[i]);
    film.albedo[i] = 0.5f * (a.albedo[i] + b.albedo[i]);
    const Vec3 n = a.normal[i] + b.normal[i];
    film.normal[i] = LengthSquared(n) > 0 ? Normalize(n) : Vec3(0);
    const float ca = a.coverage[i], cb = b.coverage[i];
    film.depth[i] = ca + cb > 0 ? (ca * a.depth[i] + cb * b.depth[i]) / (ca + cb) : 0.0f;
    film.coverage[i] = 0.5f * (ca + cb);
    film.visibility[i] = 0.5f * (a.visibility[i] + b.visibility[i]);
    film.sample_count[i] = a.sample_count[i] + b.sample_count[i];
  }
  stats->mean_spp = 2 * std::max(1, spp / 2);
  return film;
}

// The denoiser alone on a full-HD film: wall time, and CPU time (the machine may be shared).
int DenoiseHd(const Setup& s, const Scene& scene) {
  Setup hd = s;
  hd.width = 1920;
  hd.height = 1080;
  const Camera hd_camera(testing::DenoiseSceneCamera(), hd.width, hd.height);
  const Film film = Render(scene, hd_camera, Options(hd, 2));
  for (const int threads : {1, 2}) {
    DenoiseOptions d;
    d.threads = threads;
    const auto t = std::chrono::steady_clock::now();
    const std::clock_t cpu = std::clock();
    const auto out = Denoise(film, d);
    std::printf("denoise 1920x1080, %d thread(s): %.2f s wall, %.2f s CPU\n", threads, Seconds(t),
                static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC);
  }
  return 0;
}

int DenoiseExr(const std::string& path, int spp, const std::string& out) {
  Film film = ReadFrame(path, spp);
  Setup s;
  s.width = film.width;
  s.height = film.height;
  s.out = fs::path(out).parent_path();
  const std::string stem = fs::path(out).filename().string();
  for (const bool after : {false, true}) {
    // PH_DN (see Tuned) changes the "after" options.
    DenoiseOptions o = !after                 ? DenoiseOptions{}
                       : std::getenv("PH_DN") ? Tuned()
                                              : FewSampleDenoiseOptions();
    o.regression = false;
    o.threads = 2;
    if (!after) o.spatial_variance_below_spp = 0;
    const std::clock_t cpu = std::clock();
    const auto img = Denoise(film, o);
    std::printf("%s: %.3f CPU s\n", after ? "after" : "before", CpuSeconds(cpu));
    WritePreview(s, stem + (after ? "_after" : "_before"), img);
  }
  WritePreview(s, stem + "_raw", film.beauty);
  return 0;
}

// The film of FILM.exr (raytrace::WriteFilmBuffers) denoised again: --denoise-film.
int DenoiseFilm(const std::string& path, const std::string& out) {
  Film film = ReadFilmBuffers(path);
  if (const char* hi = std::getenv("PH_AOVS_FROM")) {
    // The albedo, normal, depth and visibility of another frame (e.g. a 1024-spp render of
    // the same view): how much better features would give (PH_HI_ALBEDO's measure).
    const Film f = ReadFrame(hi, 1);
    if (f.width != film.width || f.height != film.height) throw Error("PH_AOVS_FROM: size");
    film.albedo = f.albedo;
    film.normal = f.normal;
    film.depth = f.depth;
    auto in = OIIO::ImageInput::open(hi);
    const OIIO::ImageSpec spec = in->spec();
    const int v = spec.channelindex("visibility.Y");
    if (v >= 0) {
      std::vector<float> px(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
      in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data());
      for (size_t i = 0; i < film.visibility.size(); ++i)
        film.visibility[i] = px[i * spec.nchannels + v];
    }
  }
  DenoiseOptions o = Tuned();
  o.threads = 1;
  const std::clock_t cpu = std::clock();
  const auto img = Denoise(film, o);
  std::printf("%s: denoised in %.3f CPU s\n", out.c_str(), CpuSeconds(cpu));
  WriteRgbExr(out, film.width, film.height, img);
  if (std::getenv("PH_STAGES")) {
    // The stages alone, as OUT_atrous.exr and OUT_regression.exr (each the mean of the two
    // halves' outputs) and OUT_atrous_full.exr (the à-trous passes on the whole beauty).
    const std::string stem = out.substr(0, out.size() - 4);
    DenoiseOptions full = o;
    full.regression = false;
    WriteRgbExr(stem + "_atrous_full.exr", film.width, film.height, Denoise(film, full));
    const auto guide = denoise::MakeGuides(film);
    const auto [at, re] = StagesOnHalves(film, guide, o, 1);
    {
      // The regression on the whole beauty, guided by its à-trous output.
      denoise::Demodulated d = denoise::Demodulate(guide, film.beauty, film.variance, 1);
      denoise::ClampFireflies(film, guide, o.firefly_sigma, 1, &d);
      const auto clamped = d.c;
      denoise::AtrousFilter(film, guide, o, 1, &d);
      const auto r = denoise::RegressionFilter(film, guide, clamped, d, o, 1);
      std::vector<Color> whole(r.size());
      for (size_t i = 0; i < whole.size(); ++i)
        whole[i] = r[i] * guide[i].demod;
      WriteRgbExr(stem + "_regression_full.exr", film.width, film.height, whole);
    }
    WriteRgbExr(stem + "_atrous.exr", film.width, film.height, at);
    WriteRgbExr(stem + "_regression.exr", film.width, film.height, re);
  }
  return 0;
}

int Main(int argc, char** argv) {
  if (argc >= 4 && std::string(argv[1]) == "--compare") return Compare(argc, argv);
  if (argc >= 5 && std::string(argv[1]) == "--compare-corrected")
    return CompareCorrected(argc, argv);
  if (argc == 6 && std::string(argv[1]) == "--dump-row") {
    // --dump-row IMAGE.exr Y X0 X1: every channel of pixels (X0..X1, Y), one line each.
    auto in = OIIO::ImageInput::open(argv[2]);
    if (!in) return 1;
    const OIIO::ImageSpec spec = in->spec();
    std::vector<float> px(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
    in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data());
    const int y = std::atoi(argv[3]);
    for (int c = 0; c < spec.nchannels; ++c) {
      std::printf("%-14s", spec.channelnames[c].c_str());
      for (int x = std::atoi(argv[4]); x <= std::atoi(argv[5]); ++x)
        std::printf(" %8.4f", px[(static_cast<size_t>(y) * spec.width + x) * spec.nchannels + c]);
      std::printf("\n");
    }
    return 0;
  }
  if (argc == 4 && std::string(argv[1]) == "--denoise-film") return DenoiseFilm(argv[2], argv[3]);
  if (argc == 5 && std::string(argv[1]) == "--denoise-exr")
    return DenoiseExr(argv[2], std::atoi(argv[3]), argv[4]);
  Setup s;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--size" && i + 2 < argc) {
      s.width = std::atoi(argv[++i]);
      s.height = std::atoi(argv[++i]);
    } else if (a == "--ref-spp" && i + 1 < argc) {
      s.ref_spp = std::atoi(argv[++i]);
    } else if (a == "--quick") {
      s.quick = true;
    } else if (a == "--hd-only") {
      s.hd_only = true;
    } else if (a == "--out" && i + 1 < argc) {
      s.out = argv[++i];
    } else {
      std::fprintf(stderr,
                   "usage: %s [--size W H] [--ref-spp N] [--out DIR] [--quick] [--hd-only]\n",
                   argv[0]);
      return 2;
    }
  }
  fs::create_directories(s.out);
  Scene scene;
  testing::BuildDenoiseScene(&scene);
  scene.Commit();
  const Camera camera(testing::DenoiseSceneCamera(), s.width, s.height);
  g_scene = &scene;
  g_camera = &camera;

  if (s.hd_only) return DenoiseHd(s, scene);
  // The reference, cached: it is the expensive part.
  const fs::path ref_path =
      s.out / ("reference_" + std::to_string(s.width) + "x" + std::to_string(s.height) + "_" +
               std::to_string(s.ref_spp) + ".exr");
  std::vector<Color> ref;
  if (fs::exists(ref_path)) {
    int w, h;
    ref = ReadRgb(ref_path.string(), &w, &h);
  } else {
    RenderStats st;
    RenderOptions o = Options(s, s.ref_spp);
    o.seed = 1000003;  // independent of the runs measured against it
    const Film film = Render(scene, camera, o, &st);
    std::printf("reference: %d spp in %.1f s\n", s.ref_spp, st.seconds);
    WriteExr(ref_path.string(), film, ExrMetadata{});
    ref = film.beauty;
  }
  WritePreview(s, "reference", ref);

  std::printf("%dx%d, reference %d spp, 2 threads\n", s.width, s.height, s.ref_spp);
  std::printf("%-34s %8s %9s %11s %8s\n", "run", "mean spp", "CPU s", "relMSE", "SSIM");
  for (const int spp : s.quick ? std::vector<int>{64} : std::vector<int>{16, 64, 256, 1024}) {
    RenderStats st;
    const std::clock_t cpu = std::clock();
    const char* halves = std::getenv("PH_HALVES");
    Film film = halves && std::string(halves) == "independent"
                    ? RenderIndependentHalves(scene, camera, s, spp, &st)
                    : Render(scene, camera, Options(s, spp), &st);
    const double render_cpu = CpuSeconds(cpu);
    g_material = film.material_id;
    Report(("raw " + std::to_string(spp) + " spp").c_str(), film.beauty, ref, s, render_cpu,
           st.mean_spp);
    WritePreview(s, "raw_" + std::to_string(spp), film.beauty);
    film.denoised = Denoise(film, Tuned());
    Report(("raw " + std::to_string(spp) + " spp + denoised").c_str(), film.denoised, ref, s,
           CpuSeconds(cpu), st.mean_spp);
    ReportWithoutVisibility("  (denoised without visibility)", film, ref, s, st.mean_spp);
    if (std::getenv("PH_STAGES")) Stages(film, ref, s);
    WritePreview(s, "denoised_" + std::to_string(spp), film.denoised);
  }
  for (const float target :
       s.quick ? std::vector<float>{0.1f} : std::vector<float>{0.1f, 0.08f, 0.05f, 0.03f}) {
    RenderOptions o = Options(s, 1024);
    o.adaptive.enabled = true;
    o.adaptive.min_spp = 16;
    o.adaptive.target_relative_error = target;
    if (const char* e = std::getenv("PH_ADAPTIVE")) {
      std::sscanf(e, "%d %f %d", &o.adaptive.min_spp, &o.adaptive.target_relative_error, &o.spp);
    }
    RenderStats st;
    const std::clock_t cpu = std::clock();
    Film film = Render(scene, camera, o, &st);
    const double render_cpu = CpuSeconds(cpu);
    char name[64];
    std::snprintf(name, sizeof name, "adaptive %.2f (16..1024)", target);
    Report(name, film.beauty, ref, s, render_cpu, st.mean_spp);
    film.denoised = Denoise(film, Tuned());
    std::snprintf(name, sizeof name, "adaptive %.2f + denoised", target);
    Report(name, film.denoised, ref, s, CpuSeconds(cpu), st.mean_spp);
    ReportWithoutVisibility("  (denoised without visibility)", film, ref, s, st.mean_spp);
    if (std::getenv("PH_STAGES")) Stages(film, ref, s);
    std::snprintf(name, sizeof name, "adaptive_%.2f_denoised", target);
    WritePreview(s, name, film.denoised);
  }
  // Adaptive sampling driven by the denoiser's own error (DenoisedRelativeErrors), by
  // PH_DN_ADAPTIVE="min_spp target max_spp [once [cv]]", several runs separated by ';' (once:
  // the denoiser after the first pass alone; cv: DenoisedRelativeErrors's cross_validated).
  if (const char* runs = std::getenv("PH_DN_ADAPTIVE")) {
    for (const char* run = runs; run && *run;
         run = std::strchr(run, ';') ? std::strchr(run, ';') + 1 : nullptr) {
      RenderOptions o = Options(s, 1024);
      o.adaptive.enabled = true;
      int once = 0, cv = 0;
      if (std::sscanf(run, "%d %f %d %d %d", &o.adaptive.min_spp, &o.adaptive.target_relative_error,
                      &o.spp, &once, &cv) < 3)
        break;
      const DenoiseOptions dn = Tuned();
      const float floor = o.adaptive.dark_floor;
      // once: the denoiser runs after the first pass alone, and later passes scale its errors
      // by sqrt(n0 / n), as the standard error of a mean falls.
      std::vector<float> e0, n0;
      o.adaptive_errors = [&dn, floor, once, cv, &e0, &n0](const Film& f) {
        if (!once) return DenoisedRelativeErrors(f, dn, floor, cv != 0);
        if (e0.empty()) {
          e0 = DenoisedRelativeErrors(f, dn, floor, cv != 0);
          n0 = f.sample_count;
          return e0;
        }
        std::vector<float> e(e0.size());
        for (size_t i = 0; i < e.size(); ++i)
          e[i] = e0[i] * std::sqrt(n0[i] / f.sample_count[i]);
        return e;
      };
      RenderStats st;
      const std::clock_t cpu = std::clock();
      Film film = Render(scene, camera, o, &st);
      film.denoised = Denoise(film, dn);
      char name[64];
      std::snprintf(name, sizeof name, "dn-adaptive %d %.3f %d%s%s + dn", o.adaptive.min_spp,
                    o.adaptive.target_relative_error, o.spp, once ? " once" : "", cv ? " cv" : "");
      Report(name, film.denoised, ref, s, CpuSeconds(cpu), st.mean_spp);
      std::snprintf(name, sizeof name, "dn_adaptive_%d_%.3f_%d", o.adaptive.min_spp,
                    o.adaptive.target_relative_error, o.spp);
      WritePreview(s, name, film.denoised);
    }
  }
  if (s.quick) return 0;

  return DenoiseHd(s, scene);
}

}  // namespace
}  // namespace ph::raytrace

int main(int argc, char** argv) {
  return ph::raytrace::Main(argc, argv);
}
