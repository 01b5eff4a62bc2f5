// EXR layers, types and metadata, PNG output, the display transforms, atomic writes.
#include "raytrace/image_io.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/error.h"
#include "raytrace/display.h"

namespace ph::raytrace {
namespace {

namespace fs = std::filesystem;

// A folder of its own for each test and process: ctest runs tests in parallel.
fs::path TempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::temp_directory_path() / ("ph_raytrace_io_" + std::string(info->name()) +
                                                  "_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

Film TestFilm() {
  Film f(4, 2);
  for (int i = 0; i < 8; ++i) {
    f.beauty[i] = Color(0.1f * i, 0.5f, 2);
    f.albedo[i] = Color(0.3f);
    f.normal[i] = Vec3(0, 1, 0);
    f.depth[i] = 1.25f * i;
    f.object_id[i] = static_cast<float>(i % 3);
    f.material_id[i] = 7;
  }
  return f;
}

TEST(ImageIo, ExrHasLayersTypesAndMetadata) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "frame.exr").string();
  CameraParams cp;
  const Camera camera(cp, 4, 2);
  ExrMetadata meta;
  meta.spp = 64;
  meta.seed = 9;
  meta.version = "1.2.3";
  meta.camera = &camera;
  WriteExr(path, TestFilm(), meta);
  // Only the finished file is left: the temporary was renamed.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir))
    files += e.path().filename() == "frame.exr" ? 1 : 100;
  EXPECT_EQ(files, 1);

  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  std::map<std::string, OIIO::TypeDesc> channels;
  for (int c = 0; c < spec.nchannels; ++c) {
    channels[spec.channelnames[c]] = spec.channelformat(c);
  }
  EXPECT_EQ(channels["R"], OIIO::TypeDesc::HALF);
  EXPECT_EQ(channels["albedo.R"], OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(channels["N.Y"], OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(channels["depth.Z"], OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(channels["visibility.Y"], OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(channels.count("id.object"), 1u);
  EXPECT_EQ(spec.get_int_attribute("pianohands:spp"), 64);
  EXPECT_EQ(spec.get_int_attribute("pianohands:seed"), 9);
  EXPECT_EQ(spec.get_string_attribute("pianohands:version"), "1.2.3");
  EXPECT_NE(spec.find_attribute("chromaticities"), nullptr);
  EXPECT_NE(spec.find_attribute("worldToCamera"), nullptr);
  const OIIO::ParamValue* fps = spec.find_attribute("FramesPerSecond");
  ASSERT_NE(fps, nullptr);
  EXPECT_EQ(fps->get<int>(0), 24);
  EXPECT_EQ(fps->get<int>(1), 1);
  in->close();

  int w, h;
  const auto rgb = ReadRgb(path, &w, &h);
  EXPECT_EQ(w, 4);
  EXPECT_EQ(h, 2);
  EXPECT_NEAR(rgb[3].x, 0.3f, 1e-3);
  EXPECT_FLOAT_EQ(rgb[3].z, 2);
  fs::remove_all(dir);
}

// The film's buffers come back bit for bit (the denoiser's input, for --denoise-film); buffers
// the film lacks stay empty, and a file without the beauty is not a film.
TEST(ImageIo, FilmBuffersRoundTrip) {
  const fs::path dir = TempDir();
  Film f = TestFilm();
  for (int i = 0; i < 8; ++i) {
    f.variance[i] = Color(1e-3f * i, 2e-3f, 3e-3f);
    f.sample_count[i] = 16.0f + i;
    f.coverage[i] = 0.125f * i;
    f.visibility[i] = 1 - 0.1f * i;
  }
  f.beauty_even = f.beauty;
  f.beauty_odd.assign(8, Color(0.25f, 1e-7f, 3.5f));
  const std::string path = (dir / "film.exr").string();
  WriteFilmBuffers(path, f);
  const Film g = ReadFilmBuffers(path);
  ASSERT_EQ(g.width, 4);
  ASSERT_EQ(g.height, 2);
  auto same = [](const std::vector<Color>& a, const std::vector<Color>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Color)) == 0;
  };
  EXPECT_TRUE(same(g.beauty, f.beauty));
  EXPECT_TRUE(same(g.beauty_even, f.beauty_even));
  EXPECT_TRUE(same(g.beauty_odd, f.beauty_odd));
  EXPECT_TRUE(same(g.variance, f.variance));
  EXPECT_TRUE(same(g.albedo, f.albedo));
  EXPECT_TRUE(same(g.normal, f.normal));
  EXPECT_EQ(g.depth, f.depth);
  EXPECT_EQ(g.object_id, f.object_id);
  EXPECT_EQ(g.material_id, f.material_id);
  EXPECT_EQ(g.sample_count, f.sample_count);
  EXPECT_EQ(g.coverage, f.coverage);
  EXPECT_EQ(g.visibility, f.visibility);

  f.beauty_even.clear();
  f.beauty_odd.clear();
  WriteFilmBuffers(path, f);
  const Film h = ReadFilmBuffers(path);
  EXPECT_TRUE(h.beauty_even.empty());
  EXPECT_TRUE(h.beauty_odd.empty());
  EXPECT_TRUE(same(h.beauty, f.beauty));

  const std::string rgb = (dir / "rgb.exr").string();
  WriteRgbExr(rgb, 4, 2, f.beauty);
  EXPECT_THROW(ReadFilmBuffers(rgb), Error);
}

TEST(ImageIo, ExrOfAnAdaptiveRenderHasItsSampleCounts) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "frame.exr").string();
  Film film = TestFilm();
  film.denoised = film.beauty;
  for (int i = 0; i < 8; ++i)
    film.sample_count[i] = static_cast<float>(4 + 4 * i);
  ExrMetadata meta;
  WriteExr(path, film, meta);
  {
    auto in = OIIO::ImageInput::open(path);
    ASSERT_TRUE(in);
    EXPECT_EQ(in->spec().channelindex("samples.Y"), -1);  // only when asked for
  }
  meta.sample_counts = true;
  WriteExr(path, film, meta);
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  const int c = spec.channelindex("samples.Y");
  ASSERT_GE(c, 0);
  EXPECT_EQ(spec.channelformat(c), OIIO::TypeDesc::FLOAT);
  // The raw beauty keeps its half channels beside it.
  EXPECT_EQ(spec.channelformat(spec.channelindex("raw.G")), OIIO::TypeDesc::HALF);
  EXPECT_FLOAT_EQ(spec.get_float_attribute("pianohands:meanSpp"), 18);
  std::vector<float> n(8);
  ASSERT_TRUE(in->read_image(0, 0, c, c + 1, OIIO::TypeDesc::FLOAT, n.data()));
  EXPECT_EQ(n[0], 4);
  EXPECT_EQ(n[7], 32);
  in->close();
  fs::remove_all(dir);
}

TEST(ImageIo, PngRoundTripAndErrors) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "a.png").string();
  WritePng(path, 2, 1, {255, 0, 10, 0, 128, 255});
  int w, h;
  const auto rgb = ReadRgb(path, &w, &h);
  ASSERT_EQ(rgb.size(), 2u);
  EXPECT_NEAR(rgb[1].y, 128 / 255.0f, 1e-6);
  EXPECT_THROW(WritePng(path, 3, 1, {1, 2, 3}), Error);
  EXPECT_THROW(WritePng((dir / "missing/dir/a.png").string(), 1, 1, {1, 2, 3}), Error);
  EXPECT_THROW(ReadRgb((dir / "none.exr").string(), &w, &h), Error);
  fs::remove_all(dir);
}

TEST(Display, NeutralCurveAndSrgb) {
  // Identity (up to the small toe offset) in the mid-tones, a shoulder below 1 above.
  EXPECT_NEAR(NeutralToneCurve(Color(0.5f)).x, 0.46f, 1e-5);
  EXPECT_LT(NeutralToneCurve(Color(100)).x, 1);
  EXPECT_GT(NeutralToneCurve(Color(100)).x, NeutralToneCurve(Color(5)).x);
  EXPECT_NEAR(SrgbEncode(0.5f), 0.7354f, 1e-4);
  DisplayOptions no_config;
  no_config.use_installed_config = false;
  const DisplayTransform builtin(no_config);
  if (!std::getenv("OCIO")) {
    EXPECT_FALSE(builtin.uses_ocio());
    const auto px = builtin.Apply({Color(0), Color(std::nanf("")), Color(1e30f)}, 3, 1);
    EXPECT_EQ(px[0], 0);
    EXPECT_EQ(px[3], 0);  // NaN becomes black, never garbage
    EXPECT_GT(px[6], 250);
  }
}

TEST(Display, FilmicByDefaultWhenTheConfigIsInstalled) {
  if (std::getenv("OCIO") || InstalledOcioConfig().empty()) {
    GTEST_SKIP() << "$OCIO is set or blender-data is not installed (scripts/setup.sh)";
  }
  const DisplayTransform filmic{DisplayOptions{}};
  EXPECT_TRUE(filmic.uses_ocio());
  EXPECT_NE(filmic.description().find("/Filmic"), std::string::npos) << filmic.description();
  // Filmic's shoulder: 16× middle grey is not yet white, and brighter stays brighter.
  const auto px = filmic.Apply({Color(0.18f), Color(16 * 0.18f), Color(100)}, 3, 1);
  EXPECT_GT(px[0], 80);
  EXPECT_LT(px[0], 160);
  EXPECT_LT(px[3], 250);
  EXPECT_GT(px[3], px[0]);
  EXPECT_GE(px[6], px[3]);
  // Exposure: +1 stop is twice the radiance.
  DisplayOptions brighter;
  brighter.exposure_stops = 1;
  EXPECT_EQ(DisplayTransform(brighter).Apply({Color(0.09f)}, 1, 1)[1],
            filmic.Apply({Color(0.18f)}, 1, 1)[1]);
}

TEST(Display, OcioConfigViewIsApplied) {
  const fs::path dir = TempDir();
  const fs::path config = dir / "config.ocio";
  std::ofstream(config) << R"(ocio_profile_version: 1
roles:
  default: linear
  scene_linear: linear
displays:
  test:
    - !<View> {name: gamma, colorspace: gamma22}
active_displays: [test]
active_views: [gamma]
colorspaces:
  - !<ColorSpace>
    name: linear
  - !<ColorSpace>
    name: gamma22
    from_reference: !<ExponentTransform> {value: [2.2, 2.2, 2.2, 1], direction: inverse}
)";
  DisplayOptions o;
  o.ocio_config = config.string();
  const DisplayTransform t(o);
  EXPECT_TRUE(t.uses_ocio());
  const auto px = t.Apply({Color(0.5f)}, 1, 1);
  EXPECT_EQ(px[0], static_cast<uint8_t>(std::lround(std::pow(0.5, 1 / 2.2) * 255)));
  o.ocio_config = (dir / "missing.ocio").string();
  EXPECT_THROW(DisplayTransform{o}, Error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ph::raytrace
