// The tile scheduler and the per-pixel sample loop.
#include "raytrace/render.h"

#include <atomic>
#include <chrono>
#include <thread>

#include "core/error.h"

namespace ph::raytrace {
namespace {

// One thread's tallies, a cache line of its own: counters of two threads sharing a line made
// every increment a cross-core transfer (false sharing), about a tenth of the render time.
struct alignas(64) TileWork {
  RayCounts rays;
  uint64_t non_finite = 0;
};

void RenderPixel(const Scene& scene, const Camera& camera, const Filter& filter,
                 const RenderOptions& o, int x, int y, Film* film, TileWork* work) {
  Sampler sampler(o.seed, o.frame);
  Color sum(0), albedo(0), normal(0);
  double depth = 0;
  int hits = 0;
  int object = -1, material = -1;
  for (int i = 0; i < o.spp; ++i) {
    sampler.StartPixelSample(x, y, static_cast<uint32_t>(i));
    const Vec2 offset = filter.Sample(sampler.Get2D());
    const Vec2 lens = sampler.Get2D();
    const Ray ray = camera.GenerateRay({x + 0.5f + offset.x, y + 0.5f + offset.y}, lens);
    FirstHit first;
    const Color l = TracePath(scene, ray, sampler, o.path, &first, &work->rays);
    if (IsFinite(l)) {
      sum += Max(l, Color(0));
    } else {
      ++work->non_finite;
    }
    if (first.hit) {
      albedo += first.albedo;
      normal += first.normal;
      depth += camera.ViewDepth(first.p);
      ++hits;
      if (object < 0) {
        object = first.object;
        material = first.material;
      }
    }
  }
  const size_t idx = film->Index(x, y);
  const float inv = 1.0f / o.spp;
  film->beauty[idx] = sum * inv;
  film->albedo[idx] = albedo * inv;
  film->normal[idx] = LengthSquared(normal) > 0 ? Normalize(normal) : Vec3(0);
  film->depth[idx] = hits > 0 ? static_cast<float>(depth / hits) : 0.0f;
  film->object_id[idx] = static_cast<float>(object);
  film->material_id[idx] = static_cast<float>(material);
}

}  // namespace

Film Render(const Scene& scene, const Camera& camera, const RenderOptions& o, RenderStats* stats) {
  if (o.width <= 0 || o.height <= 0) throw Error("render: the resolution must be positive");
  if (o.spp < 1) throw Error("render: at least one sample per pixel");
  if (o.path.max_depth < 1) throw Error("render: the maximum depth must be at least 1");
  if (o.tile_px < 1 || o.threads < 0) throw Error("render: bad tile size or thread count");
  const Filter filter(o.filter);
  const auto start = std::chrono::steady_clock::now();

  Film film(o.width, o.height);
  const int tiles_x = (o.width + o.tile_px - 1) / o.tile_px;
  const int tiles_y = (o.height + o.tile_px - 1) / o.tile_px;
  const int num_tiles = tiles_x * tiles_y;
  int threads = o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min(threads, num_tiles));

  // Each pixel is written by exactly one thread and depends on nothing but its own seed.
  std::atomic<int> next{0};
  std::vector<TileWork> work(threads);
  auto worker = [&](int t) {
    // Tallied on this thread's stack and published once, at the end.
    TileWork local;
    for (int tile = next++; tile < num_tiles; tile = next++) {
      const int x0 = (tile % tiles_x) * o.tile_px, y0 = (tile / tiles_x) * o.tile_px;
      for (int y = y0; y < std::min(y0 + o.tile_px, o.height); ++y) {
        for (int x = x0; x < std::min(x0 + o.tile_px, o.width); ++x) {
          RenderPixel(scene, camera, filter, o, x, y, &film, &local);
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

  if (stats) {
    *stats = RenderStats{};
    for (const TileWork& w : work) {
      stats->rays.extension += w.rays.extension;
      stats->rays.shadow += w.rays.shadow;
      stats->non_finite += w.non_finite;
    }
    stats->camera_rays = static_cast<uint64_t>(o.width) * o.height * o.spp;
    stats->threads = threads;
    stats->seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return film;
}

}  // namespace ph::raytrace
