// The display transform for PNGs: an OpenColorIO view (Filmic by default) when a config is
// given or installed, otherwise a neutral built-in tone curve and the sRGB encoding.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "raytrace/vec.h"

namespace ph::raytrace {

struct DisplayOptions {
  // An OpenColorIO config file; empty means $OCIO, then the config the set-up installs
  // (InstalledOcioConfig), and when there is none either, the built-in curve. The input is
  // the config's scene_linear role.
  std::string ocio_config;
  std::string display;  // empty: the config's default display
  // Empty: the display's "Filmic" view when it has one, else its default view (e.g. ACES).
  std::string view;
  float exposure_stops = 0;
  // False: without ocio_config or $OCIO, the built-in curve even if a config is installed.
  bool use_installed_config = true;
};

// Blender's Filmic config (Debian's blender-data, which scripts/setup.sh installs), or ""
// when it is not installed.
std::string InstalledOcioConfig();

class DisplayTransform {
 public:
  // Throws ph::Error when the config cannot be read or has no such display or view.
  explicit DisplayTransform(const DisplayOptions& options);
  ~DisplayTransform();

  // Linear Rec.709 radiance → 8-bit display RGB, three bytes a pixel. NaN and Inf map to 0.
  std::vector<uint8_t> Apply(const std::vector<Color>& rgb, int width, int height) const;
  bool uses_ocio() const { return processor_ != nullptr; }
  // "OCIO <config>: <display>/<view>" or "built-in neutral curve + sRGB".
  const std::string& description() const { return description_; }

 private:
  std::shared_ptr<const void> processor_;  // an OCIO::ConstCPUProcessorRcPtr, type-erased
  float exposure_;
  std::string description_;
};

// Khronos PBR Neutral tone mapping (2024): identity below 0.76, a soft shoulder to 1 above.
Color NeutralToneCurve(const Color& c);
float SrgbEncode(float linear);

}  // namespace ph::raytrace
