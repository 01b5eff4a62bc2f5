// The tile scheduler and the per-pixel sample loop.
#include "raytrace/render.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "core/check.h"
#include "core/error.h"

namespace ph::raytrace {
namespace {

// One thread's tallies, a cache line of its own: counters of two threads sharing a line made
// every increment a cross-core transfer (false sharing), about a tenth of the render time.
struct alignas(64) TileWork {
  RayCounts rays;
  uint64_t non_finite = 0;
};

// A pixel's running sums over the samples taken so far.
struct PixelSums {
  Color sum{0}, sum_sq{0}, albedo{0}, normal{0};
  double depth = 0;
  float visibility = 0;
  int hits = 0, samples = 0;
  int object = -1, material = -1;
  // Sums and counts of the even- and odd-numbered samples (the film's two half buffers).
  Color half_sum[2] = {Color(0), Color(0)};
  int half_samples[2] = {0, 0};
};

// Adds samples [begin, end) of pixel (x, y) to *p: sample i is the same in any pass.
// Sample i belongs to half buffer h = i & 1 and is sample i >> 1 of that half's own sampler.
// The denoiser's cross-validation needs the halves to be independent estimates: split out of
// one Owen-scrambled Sobol sequence, even and odd samples are stratified against each other
// and the halves came out anti-correlated ((A − B)² / 4 overstated the squared error of the
// full mean about sixfold on the denoiser's benchmark scene).
void SamplePixel(const Scene& scene, const Camera& camera, const Filter& filter,
                 const RenderOptions& o, int x, int y, int begin, int end, PixelSums* p,
                 TileWork* work) {
  // Half 0 keeps the seed; half 1's is hashed from it (the salt is arbitrary).
  Sampler samplers[2] = {Sampler(o.seed, o.frame),
                         Sampler(HashCombine(o.seed, 0x68616c66u), o.frame)};
  for (int i = begin; i < end; ++i) {
    // The pixel's place in the camera's image: its seeds and ray are those of the uncropped
    // image.
    const int cx = x + o.crop_x, cy = y + o.crop_y;
    Sampler& sampler = samplers[i & 1];
    sampler.StartPixelSample(cx, cy, static_cast<uint32_t>(i) >> 1);
    const Vec2 offset = filter.Sample(sampler.Get2D());
    // A pinhole's lens dimensions are skipped, not drawn (~90 instructions a sample): the
    // numbers the path draws after them stay the same.
    Vec2 lens;
    if (camera.UsesLens()) {
      lens = sampler.Get2D();
    } else {
      sampler.Skip2D();
    }
    Ray ray = camera.GenerateRay({cx + 0.5f + offset.x, cy + 0.5f + offset.y}, lens);
    // Without motion blur the frame's time is the middle of a centred shutter, else its start.
    ray.time = o.shutter.enabled ? sampler.Get1D() : (o.shutter.centred ? 0.5f : 0.0f);
    FirstHit first;
    ++p->half_samples[i & 1];
    const Color l = TracePath(scene, ray, sampler, o.path, &first, &work->rays);
    if (IsFinite(l)) {
      const Color v = Max(l, Color(0));
      p->sum += v;
      p->sum_sq += v * v;
      p->half_sum[i & 1] += v;
    } else {
      ++work->non_finite;
    }
    if (first.hit) {
      p->albedo += first.albedo;
      p->normal += first.normal;
      p->depth += camera.ViewDepth(first.p);
      p->visibility += first.visibility;
      ++p->hits;
      if (p->object < 0) {
        p->object = first.object;
        p->material = first.material;
      }
    }
  }
  p->samples = std::max(p->samples, end);
}

// Writes the pixel's means (and the variance of the beauty's mean) into the film.
void Resolve(const PixelSums& p, size_t idx, Film* film) {
  const float n = static_cast<float>(p.samples);
  const float inv = 1.0f / n;
  film->beauty[idx] = p.sum * inv;
  film->albedo[idx] = p.albedo * inv;
  film->normal[idx] = LengthSquared(p.normal) > 0 ? Normalize(p.normal) : Vec3(0);
  film->depth[idx] = p.hits > 0 ? static_cast<float>(p.depth / p.hits) : 0.0f;
  film->object_id[idx] = static_cast<float>(p.object);
  film->material_id[idx] = static_cast<float>(p.material);
  // Unbiased sample variance over n, then of the mean: s² / n.
  film->variance[idx] =
      p.samples > 1 ? Max(p.sum_sq - p.sum * p.sum * inv, Color(0)) * (inv / (n - 1)) : Color(0);
  film->sample_count[idx] = n;
  film->coverage[idx] = static_cast<float>(p.hits) * inv;
  film->visibility[idx] = p.visibility * inv;
  for (int h = 0; h < 2; ++h) {
    std::vector<Color>& half = h == 0 ? film->beauty_even : film->beauty_odd;
    half[idx] = p.half_samples[h] > 0 ? p.half_sum[h] / static_cast<float>(p.half_samples[h])
                                      : film->beauty[idx];
  }
}

// The relative error of each pixel's luminance, σ_mean / (L + floor).
std::vector<float> RelativeErrors(const Film& film, float dark_floor) {
  std::vector<float> e(film.beauty.size());
  const Color w(0.2126f, 0.7152f, 0.0722f);  // Rec.709 luminance weights, channels independent
  for (size_t i = 0; i < e.size(); ++i) {
    const float var = Dot(w * w, film.variance[i]);
    e[i] = std::sqrt(var) / (Luminance(film.beauty[i]) + dark_floor);
  }
  return e;
}

// Samples each pixel takes in the next pass (0 when it is done): a pixel continues while the
// largest error of its 3×3 neighbourhood is above the target, so that a pixel whose few
// samples happened to agree does not stop beside a noisy one.
int PlanPass(const Film& film, const std::vector<PixelSums>& sums, const RenderOptions& o,
             std::vector<int>* count) {
  const std::vector<float> e =
      o.adaptive_errors ? o.adaptive_errors(film) : RelativeErrors(film, o.adaptive.dark_floor);
  PH_CHECK(e.size() == film.beauty.size());
  int active = 0;
  for (int y = 0; y < film.height; ++y) {
    for (int x = 0; x < film.width; ++x) {
      const size_t idx = film.Index(x, y);
      const int n = sums[idx].samples;
      float worst = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int qx = std::clamp(x + dx, 0, film.width - 1);
          const int qy = std::clamp(y + dy, 0, film.height - 1);
          worst = std::max(worst, e[film.Index(qx, qy)]);
        }
      }
      (*count)[idx] = worst > o.adaptive.target_relative_error ? std::min(n, o.spp - n) : 0;
      active += (*count)[idx] > 0;
    }
  }
  return active;
}

}  // namespace

Film Render(const Scene& scene, const Camera& camera, const RenderOptions& o, RenderStats* stats) {
  if (o.width <= 0 || o.height <= 0) throw Error("render: the resolution must be positive");
  if (o.spp < 1) throw Error("render: at least one sample per pixel");
  if (o.path.max_depth < 1) throw Error("render: the maximum depth must be at least 1");
  if (o.tile_px < 1 || o.threads < 0) throw Error("render: bad tile size or thread count");
  if (o.crop_x < 0 || o.crop_y < 0) throw Error("render: the crop's corner must not be negative");
  if (!(o.shutter.angle_deg > 0 && o.shutter.angle_deg <= 360)) {
    throw Error("render: the shutter angle must lie in (0, 360] degrees");
  }
  if (o.adaptive.enabled && !(o.adaptive.min_spp >= 1 && o.adaptive.target_relative_error > 0 &&
                              o.adaptive.dark_floor >= 0)) {
    throw Error(
        "render: adaptive sampling needs min_spp >= 1, a positive error target and a "
        "non-negative dark floor");
  }
  const Filter filter(o.filter);
  const auto start = std::chrono::steady_clock::now();

  Film film(o.width, o.height);
  film.beauty_even.assign(film.beauty.size(), Color(0));
  film.beauty_odd.assign(film.beauty.size(), Color(0));
  const int tiles_x = (o.width + o.tile_px - 1) / o.tile_px;
  const int tiles_y = (o.height + o.tile_px - 1) / o.tile_px;
  const int num_tiles = tiles_x * tiles_y;
  int threads = o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min(threads, num_tiles));

  // Pixel sums persist across passes only when there is more than one pass.
  const bool adaptive = o.adaptive.enabled && o.adaptive.min_spp < o.spp;
  std::vector<PixelSums> sums(adaptive ? film.beauty.size() : 0);
  // Samples each pixel takes in the current pass.
  std::vector<int> count(film.beauty.size(), adaptive ? o.adaptive.min_spp : o.spp);

  // Each pixel is written by exactly one thread per pass and depends on nothing but its own
  // seed (and, between passes, on the previous pass's film).
  std::vector<TileWork> work(threads);
  int passes = 0;
  for (int active = static_cast<int>(count.size()); active > 0;
       active = adaptive ? PlanPass(film, sums, o, &count) : 0) {
    ++passes;
    std::atomic<int> next{0};
    auto worker = [&](int t) {
      // Tallied on this thread's stack and published once, at the end.
      TileWork local = work[t];
      for (int tile = next++; tile < num_tiles; tile = next++) {
        const int x0 = (tile % tiles_x) * o.tile_px, y0 = (tile / tiles_x) * o.tile_px;
        for (int y = y0; y < std::min(y0 + o.tile_px, o.height); ++y) {
          for (int x = x0; x < std::min(x0 + o.tile_px, o.width); ++x) {
            const size_t idx = film.Index(x, y);
            if (count[idx] == 0) continue;
            PixelSums one;
            PixelSums& p = adaptive ? sums[idx] : one;
            SamplePixel(scene, camera, filter, o, x, y, p.samples, p.samples + count[idx], &p,
                        &local);
            Resolve(p, idx, &film);
          }
        }
      }
      work[t] = local;
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t)
      pool.emplace_back(worker, t);
    worker(0);
    for (auto& th : pool)
      th.join();
  }

  if (stats) {
    *stats = RenderStats{};
    for (const TileWork& w : work) {
      stats->rays.extension += w.rays.extension;
      stats->rays.shadow += w.rays.shadow;
      stats->non_finite += w.non_finite;
    }
    for (const float n : film.sample_count)
      stats->camera_rays += static_cast<uint64_t>(n);
    stats->mean_spp = static_cast<double>(stats->camera_rays) / film.sample_count.size();
    stats->passes = passes;
    stats->threads = threads;
    stats->seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return film;
}

}  // namespace ph::raytrace
