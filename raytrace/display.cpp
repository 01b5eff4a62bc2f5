// OpenColorIO views and the built-in neutral tone curve.
#include "raytrace/display.h"

#include <OpenColorIO/OpenColorIO.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "core/error.h"

namespace ph::raytrace {

namespace OCIO = OCIO_NAMESPACE;

Color NeutralToneCurve(const Color& c_in) {
  constexpr float kStart = 0.8f - 0.04f, kDesaturation = 0.15f;
  Color c = c_in;
  const float x = MinComponent(c);
  const float offset = x < 0.08f ? x - 6.25f * x * x : 0.04f;
  c -= Color(offset);
  const float peak = MaxComponent(c);
  if (peak < kStart) return c;
  const float d = 1 - kStart;
  const float new_peak = 1 - d * d / (peak + d - kStart);
  c *= new_peak / peak;
  const float g = 1 - 1 / (kDesaturation * (peak - new_peak) + 1);
  return Lerp(g, c, Color(new_peak));
}

float SrgbEncode(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
}

std::string InstalledOcioConfig() {
  // Where Debian's blender-data puts Blender's colour management (Filmic, Troy Sobotka).
  static const char* const kConfigs[] = {
      "/usr/share/blender/datafiles/colormanagement/config.ocio"};
  for (const char* c : kConfigs) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(c, ec)) return c;
  }
  return "";
}

DisplayTransform::DisplayTransform(const DisplayOptions& o)
    : exposure_(std::exp2(o.exposure_stops)) {
  std::string path = o.ocio_config;
  if (path.empty()) {
    if (const char* env = std::getenv("OCIO")) path = env;
  }
  if (path.empty() && o.use_installed_config) path = InstalledOcioConfig();
  if (path.empty()) {
    description_ = "built-in neutral curve + sRGB";
    return;
  }
  try {
    OCIO::ConstConfigRcPtr config = OCIO::Config::CreateFromFile(path.c_str());
    const std::string display = o.display.empty() ? config->getDefaultDisplay() : o.display;
    std::string view = o.view;
    if (view.empty()) {
      view = config->getDefaultView(display.c_str());
      for (int i = 0; i < config->getNumViews(display.c_str()); ++i) {
        if (std::string(config->getView(display.c_str(), i)) == "Filmic") view = "Filmic";
      }
    }
    OCIO::DisplayViewTransformRcPtr t = OCIO::DisplayViewTransform::Create();
    t->setSrc(OCIO::ROLE_SCENE_LINEAR);
    t->setDisplay(display.c_str());
    t->setView(view.c_str());
    OCIO::ConstProcessorRcPtr proc = config->getProcessor(t);
    processor_ = std::make_shared<OCIO::ConstCPUProcessorRcPtr>(proc->getDefaultCPUProcessor());
    description_ = "OCIO " + path + ": " + display + "/" + view;
  } catch (const OCIO::Exception& e) {
    throw Error(SourceLocation{path}, std::string("OpenColorIO: ") + e.what());
  }
}

DisplayTransform::~DisplayTransform() = default;

std::vector<uint8_t> DisplayTransform::Apply(const std::vector<Color>& rgb, int width,
                                             int height) const {
  std::vector<float> buf(rgb.size() * 3);
  for (size_t i = 0; i < rgb.size(); ++i) {
    Color c = IsFinite(rgb[i]) ? Max(rgb[i], Color(0)) * exposure_ : Color(0);
    if (!processor_) {
      c = NeutralToneCurve(c);
      c = {SrgbEncode(c.x), SrgbEncode(c.y), SrgbEncode(c.z)};
    }
    buf[3 * i] = c.x;
    buf[3 * i + 1] = c.y;
    buf[3 * i + 2] = c.z;
  }
  if (processor_) {
    const auto& cpu = *static_cast<const OCIO::ConstCPUProcessorRcPtr*>(processor_.get());
    OCIO::PackedImageDesc img(buf.data(), width, height, 3);
    cpu->apply(img);
  }
  std::vector<uint8_t> out(buf.size());
  for (size_t i = 0; i < buf.size(); ++i) {
    const float v = std::isfinite(buf[i]) ? std::clamp(buf[i], 0.0f, 1.0f) : 0.0f;
    out[i] = static_cast<uint8_t>(std::lround(v * 255));
  }
  return out;
}

}  // namespace ph::raytrace
