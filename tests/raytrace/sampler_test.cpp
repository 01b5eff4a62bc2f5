// The sampler: range, determinism, stratification of the Owen-scrambled Sobol points.
#include "raytrace/sampler.h"

#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "raytrace/distribution.h"

namespace ph::raytrace {
namespace {

TEST(Sampler, ValuesLieInTheUnitInterval) {
  Sampler s(7, 0);
  for (uint32_t i = 0; i < 4096; ++i) {
    s.StartPixelSample(3, 5, i);
    for (int d = 0; d < 8; ++d) {
      const float v = s.Get1D();
      EXPECT_GE(v, 0);
      EXPECT_LT(v, 1);
    }
  }
}

TEST(Sampler, SameInputsGiveSameNumbersAndOthersDiffer) {
  Sampler a(1, 2), b(1, 2), c(2, 2), d(1, 3);
  a.StartPixelSample(10, 20, 5);
  b.StartPixelSample(10, 20, 5);
  c.StartPixelSample(10, 20, 5);
  d.StartPixelSample(10, 20, 5);
  const float va = a.Get1D();
  EXPECT_EQ(va, b.Get1D());
  EXPECT_NE(va, c.Get1D());
  EXPECT_NE(va, d.Get1D());
  Sampler e(1, 2);
  e.StartPixelSample(11, 20, 5);
  EXPECT_NE(va, e.Get1D());
}

// The sampler keeps a pixel's scramble seeds between its samples: the numbers must not depend
// on which pixels, samples or mix of 1-D and 2-D draws came before.
TEST(Sampler, NumbersDoNotDependOnWhatTheSamplerDrewBefore) {
  // Draw k is 1-D when bit k of `pattern` is set, else 2-D; 24 draws cross the stratified
  // dimensions into the hashed ones.
  auto draw = [](Sampler& s, int px, int py, uint32_t index, uint32_t pattern) {
    std::vector<float> v;
    s.StartPixelSample(px, py, index);
    for (int k = 0; k < 24; ++k) {
      if (pattern >> k & 1u) {
        v.push_back(s.Get1D());
      } else {
        const Vec2 p = s.Get2D();
        v.push_back(p.x);
        v.push_back(p.y);
      }
    }
    return v;
  };
  constexpr uint32_t kPattern = 0x5a3c96u;
  Sampler reused(4, 1);
  for (uint32_t i = 0; i < 8; ++i) {
    // Another pixel first, with the opposite mix of draws at the same dimensions.
    draw(reused, 9, 9, i, ~kPattern);
    Sampler fresh(4, 1);
    EXPECT_EQ(draw(reused, 3, 4, i, kPattern), draw(fresh, 3, 4, i, kPattern)) << i;
    // The same pixel again, the other mix, a later sample: as from a fresh sampler.
    Sampler fresh_other(4, 1);
    EXPECT_EQ(draw(reused, 3, 4, i + 8, ~kPattern), draw(fresh_other, 3, 4, i + 8, ~kPattern));
  }
}

// Skipping a dimension (a lobe that ignores its lobe choice, a pinhole's lens) leaves the
// draws after it as they are when it is drawn.
TEST(Sampler, SkippedDimensionsLeaveTheLaterDrawsAsTheyAre) {
  for (uint32_t i = 0; i < 16; ++i) {
    Sampler drawn(5, 2), skipped(5, 2);
    drawn.StartPixelSample(7, 3, i);
    skipped.StartPixelSample(7, 3, i);
    // Across the stratified dimensions into the hashed ones.
    for (int k = 0; k < 8; ++k) {
      drawn.Get1D();
      drawn.Get2D();
      const Vec2 a = drawn.Get2D();
      skipped.Skip1D();
      skipped.Skip2D();
      const Vec2 b = skipped.Get2D();
      EXPECT_EQ(a.x, b.x);
      EXPECT_EQ(a.y, b.y);
      EXPECT_EQ(drawn.dimension(), skipped.dimension());
    }
  }
}

// Every power-of-two prefix of an Owen-scrambled (0,2)-sequence puts exactly one point in
// each elementary interval: here each of the n columns, n rows and √n×√n squares.
TEST(Sampler, TwoDimensionalPointsAreStratified) {
  constexpr int kN = 256, kRoot = 16;
  for (int pixel = 0; pixel < 4; ++pixel) {
    Sampler s(42, 0);
    std::set<int> cols, rows, cells;
    for (uint32_t i = 0; i < kN; ++i) {
      s.StartPixelSample(pixel, 0, i);
      s.Get1D();  // some other dimension first, as the integrator does
      const Vec2 p = s.Get2D();
      cols.insert(static_cast<int>(p.x * kN));
      rows.insert(static_cast<int>(p.y * kN));
      cells.insert(static_cast<int>(p.y * kRoot) * kRoot + static_cast<int>(p.x * kRoot));
    }
    EXPECT_EQ(cols.size(), static_cast<size_t>(kN));
    EXPECT_EQ(rows.size(), static_cast<size_t>(kN));
    EXPECT_EQ(cells.size(), static_cast<size_t>(kN));
  }
}

// A padded pair deeper in the path (its own index shuffle and scramble) at the sample counts
// renders use: 16 and 64 points of it fill every elementary interval of area 1/n exactly once
// (n × 1, n/2 × 2, ..., 1 × n), the (0,2)-sequence's stratification at every aspect.
TEST(Sampler, PaddedPairsAreStratifiedAt16And64Samples) {
  for (const int n : {16, 64}) {
    for (int pixel = 0; pixel < 8; ++pixel) {
      Sampler s(7, 3);
      std::vector<Vec2> points;
      for (uint32_t i = 0; i < static_cast<uint32_t>(n); ++i) {
        s.StartPixelSample(pixel, 2 * pixel, i);
        s.Get2D();
        s.Get2D();
        s.Get1D();
        s.Get2D();  // dimensions 5 and 6
        s.Get1D();
        points.push_back(s.Get2D());  // dimensions 8 and 9
      }
      for (int cols = 1; cols <= n; cols *= 2) {
        const int rows = n / cols;
        std::set<int> cells;
        for (const Vec2& p : points) {
          cells.insert(static_cast<int>(p.y * rows) * cols + static_cast<int>(p.x * cols));
        }
        EXPECT_EQ(cells.size(), static_cast<size_t>(n))
            << n << " samples, pixel " << pixel << ", " << cols << " x " << rows;
      }
    }
  }
}

TEST(Sampler, DimensionsAreDecorrelated) {
  // Sample correlation between dimension 0 and 2 over many points is near zero.
  Sampler s(3, 0);
  double sx = 0, sy = 0, sxy = 0, sxx = 0, syy = 0;
  const int n = 4096;
  for (int i = 0; i < n; ++i) {
    s.StartPixelSample(0, 0, static_cast<uint32_t>(i));
    const double x = s.Get1D();
    s.Get1D();
    const double y = s.Get1D();
    sx += x;
    sy += y;
    sxy += x * y;
    sxx += x * x;
    syy += y * y;
  }
  const double cov = sxy / n - sx / n * sy / n;
  const double r = cov / std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
  EXPECT_LT(std::abs(r), 0.06);
}

TEST(Distribution, SamplesFollowTheTabulatedFunction) {
  const Distribution1D d({1, 0, 3});
  float pdf;
  int bin;
  EXPECT_NEAR(d.Sample(0.1f, &pdf, &bin), 0.4f / 3, 1e-6);
  EXPECT_EQ(bin, 0);
  EXPECT_FLOAT_EQ(pdf, 0.75f);
  d.Sample(0.5f, &pdf, &bin);
  EXPECT_EQ(bin, 2);
  EXPECT_FLOAT_EQ(pdf, 2.25f);
  EXPECT_FLOAT_EQ(d.Pdf(0.5f), 0);
  float pmf;
  EXPECT_EQ(d.SampleDiscrete(0.9f, &pmf), 2);
  EXPECT_FLOAT_EQ(pmf, 0.75f);
}

}  // namespace
}  // namespace ph::raytrace
