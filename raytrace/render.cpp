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

// The film's total after the pass that follows one of `total` samples: 1.5 times it, at most
// the budget. Passes are cheap (the planner's error estimate is: the denoiser's in halves costs
// a few % of a 64-spp render each time) and the later ones place their samples on better
// estimates. On the overhead Für Elise crop (issue 6: 64 spp on average from 16, the
// denoiser's error, dark floor 0.1), corrected relMSE: doubling 7.65e-4, × 4 8.12e-4, × 1.5
// 7.37e-4 (run-to-run spread of about ±2%).
int64_t NextBudgetTotal(int64_t total, int64_t budget) {
  return std::min(total + total / 2, budget);
}

// Samples each pixel takes in the next budget pass, which brings the film's total to `total`
// (see AdaptiveOptions::mean_spp); returns the pixels that take any.
int PlanBudgetPass(const Film& film, const std::vector<PixelSums>& sums, const RenderOptions& o,
                   int64_t total, std::vector<int>* count) {
  const size_t n = film.beauty.size();
  const std::vector<float> e =
      o.adaptive_errors ? o.adaptive_errors(film) : RelativeErrors(film, o.adaptive.dark_floor);
  PH_CHECK(e.size() == n);
  // Per-sample squared errors e² n, then their 3×3 means.
  std::vector<double> v(n), s(n);
  for (size_t i = 0; i < n; ++i) {
    const double ei = std::isfinite(e[i]) ? e[i] : 0.0;
    v[i] = ei * ei * sums[i].samples;
  }
  double mean_s = 0;
  for (int y = 0; y < film.height; ++y) {
    for (int x = 0; x < film.width; ++x) {
      double sum = 0;
      int k = 0;
      for (int qy = std::max(y - 1, 0); qy <= std::min(y + 1, film.height - 1); ++qy) {
        for (int qx = std::max(x - 1, 0); qx <= std::min(x + 1, film.width - 1); ++qx) {
          sum += v[film.Index(qx, qy)];
          ++k;
        }
      }
      const size_t idx = film.Index(x, y);
      s[idx] = std::sqrt(sum / k);
      mean_s += s[idx];
    }
  }
  mean_s /= static_cast<double>(n);
  // A pixel of no measured error (all its samples agreed) still gets a share of what the
  // others cannot take, so that the budget is spent; where every pixel measured none, evenly.
  const double least = mean_s > 0 ? 1e-3 * mean_s : 1.0;
  for (double& si : s)
    si = std::max(si, least);
  // λ by bisection on the total it gives, which rises with it: Σ clamp(λ s, n, spp).
  auto wanted = [&](double lambda) {
    double t = 0;
    for (size_t i = 0; i < n; ++i)
      t += std::clamp(lambda * s[i], static_cast<double>(sums[i].samples),
                      static_cast<double>(o.spp));
    return t;
  };
  double lo = 0, hi = 1;
  while (wanted(hi) < static_cast<double>(total) && hi < 1e300)
    hi *= 2;
  for (int it = 0; it < 100 && hi > lo * (1 + 1e-12); ++it) {
    const double mid = 0.5 * (lo + hi);
    (wanted(mid) < static_cast<double>(total) ? lo : hi) = mid;
  }
  // Whole samples: each pixel's share rounded down, then one more to the pixels of the largest
  // fractions (ties to the lower index) until the total is reached.
  std::vector<double> frac(n, -1);
  int64_t given = 0;
  for (size_t i = 0; i < n; ++i) {
    const int have = sums[i].samples;
    const double want =
        std::clamp(hi * s[i], static_cast<double>(have), static_cast<double>(o.spp));
    const int whole = static_cast<int>(std::floor(want));
    (*count)[i] = whole - have;
    given += whole;
    if (whole < o.spp) frac[i] = want - whole;
  }
  if (given < total) {
    std::vector<uint32_t> order(n);
    for (size_t i = 0; i < n; ++i)
      order[i] = static_cast<uint32_t>(i);
    const auto before = [&](uint32_t a, uint32_t b) {
      return frac[a] != frac[b] ? frac[a] > frac[b] : a < b;
    };
    const size_t extra = static_cast<size_t>(std::min<int64_t>(total - given, n));
    std::nth_element(order.begin(), order.begin() + (extra - 1), order.end(), before);
    for (size_t k = 0; k < extra; ++k) {
      if (frac[order[k]] >= 0) ++(*count)[order[k]];
    }
  }
  int active = 0;
  for (size_t i = 0; i < n; ++i)
    active += (*count)[i] > 0;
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
  const bool budget = o.adaptive.enabled && o.adaptive.mean_spp != 0;
  if (budget && !(o.adaptive.mean_spp >= o.adaptive.min_spp && o.adaptive.mean_spp <= o.spp)) {
    throw Error("render: an adaptive sample budget (mean_spp) must lie in [min_spp, spp]");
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
  // With a budget: the film's total after the current pass, and the budget.
  const int64_t pixels = static_cast<int64_t>(count.size());
  int64_t total = pixels * (adaptive ? o.adaptive.min_spp : o.spp);
  const int64_t budget_total =
      budget ? std::llround(static_cast<double>(o.adaptive.mean_spp) * pixels) : 0;
  auto plan = [&]() -> int {
    if (!adaptive) return 0;
    if (!budget) return PlanPass(film, sums, o, &count);
    if (total >= budget_total) return 0;
    total = NextBudgetTotal(total, budget_total);
    return PlanBudgetPass(film, sums, o, total, &count);
  };
  for (int active = static_cast<int>(count.size()); active > 0; active = plan()) {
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
