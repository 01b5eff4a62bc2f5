// The skin's fine relief as a height field in the rest frame, made from the model's bones (no
// image assets): knuckle wrinkles, flexion creases, the palm's main lines and pores, which the
// renderer's bump mapping (raytrace/bump.h) turns into shading detail finer than the mesh.
#pragma once

#include <Eigen/Core>

#include <memory>
#include <vector>

#include "raytrace/texture.h"
#include "solver/arm_model.h"

namespace ph::scene {

// Depths are how far a groove or pit sinks below the surface at its deepest (m); widths a
// groove's full width across (m); sizes a noise's feature size (m). A depth of 0 leaves that kind
// out. config/scene/default.toml's [player.skin.relief] documents each key.
struct SkinReliefOptions {
  bool enabled = true;
  // Transverse wrinkles across the back of each PIP, DIP and the thumb's IP: `dorsal_count`
  // grooves dorsal_spacing_m apart, the middle one dorsal_depth_m deep, the outer ones down to
  // 60 % of it.
  float dorsal_depth_m = 0.0003f;
  float dorsal_width_m = 0.0012f;
  int dorsal_count = 4;
  float dorsal_spacing_m = 0.0016f;
  // The same over each MCP and the thumb's MCP (the knuckles of the fist), mcp_count grooves
  // 1.5 dorsal_spacing_m apart and 1.5 dorsal_width_m wide.
  float mcp_depth_m = 0.0002f;
  int mcp_count = 2;
  // Flexion creases on the palm's side: two at each PIP and at each finger's base (a third of
  // the proximal phalanx past the MCP), one at each DIP and the thumb's IP, two at the thumb's
  // MCP.
  float palmar_depth_m = 0.0005f;
  float palmar_width_m = 0.001f;
  // The palm's thenar, proximal and distal transverse creases.
  float palm_line_depth_m = 0.0006f;
  float palm_line_width_m = 0.0015f;
  // Pores: shallow pits where a value noise of feature size pore_size_m peaks; and a finer
  // undulation of fine_size_m over all the skin.
  float pore_depth_m = 0.00005f;
  float pore_size_m = 0.0004f;
  float fine_depth_m = 0.00002f;
  float fine_size_m = 0.00025f;
  // What a bump cannot show: the crease's shadow and pigment. The skin's colour darkens by this
  // fraction (0..1) in a groove 0.5 mm deep, proportionally less in shallower ones.
  float cavity_darkening = 0.3f;
};

// Throws ph::Error naming the first value out of range (depths 0..1 mm, widths 0.1..5 mm,
// counts 0..6, spacing at least half the width and at most 5 mm, sizes 0.05..5 mm).
void ValidateSkinRelief(const SkinReliefOptions& options);

// The skin's colour `base` (or the constant `base_color` when base is null) darkened in the
// relief's grooves and pits by options.cavity_darkening (see above), looked up at
// TextureContext::p_rest.
std::shared_ptr<const raytrace::Texture> MakeCreasedSkinTexture(
    std::shared_ptr<const raytrace::Texture> base, const raytrace::Color& base_color,
    std::shared_ptr<const class SkinRelief> relief);

// The height field (m, along the outward normal, 0 for smooth skin, negative in grooves and
// pits) of the skin of `model` at RestPose(model), in K (m): the texture's x at
// TextureContext::p_rest, with its analytic gradient (RestGradient ignores the step).
class SkinRelief : public raytrace::Texture {
 public:
  SkinRelief(const solver::ArmModel& model, const SkinReliefOptions& options);
  // Height (m) at p (K, m) and, when grad is not null, its gradient (unitless).
  float Height(const raytrace::Vec3& p, raytrace::Vec3* grad) const;
  raytrace::Color Eval(const raytrace::TextureContext& ctx) const override;
  raytrace::Vec3 RestGradient(const raytrace::TextureContext& ctx, float step_m) const override;

  // A crease site at a joint, in K: centre (m), unit axis along the digit, unit dorsal
  // direction (away from the pad), for tests and for finding the creases.
  struct Site {
    raytrace::Vec3 centre, axis, dorsal;
    int joint = 0;
    bool mcp = false;
    // Grooves along the axis: offsets from the centre (m) and depths (m), on the back and on
    // the palm's side, and how far from the centre along the axis any of them reaches (m).
    std::vector<float> back_offset, back_depth, palm_offset;
    float back_half_width = 0, palm_half_width = 0, reach = 0;
    // The grooves fade out between these distances from the axis (m), so that they stay on
    // their own digit: the skin over an MCP lies 11.5–12 mm out, over a PIP or DIP 7.5–10 mm.
    float fade_start = 0, fade_end = 0;
  };
  const std::vector<Site>& sites() const { return sites_; }
  const SkinReliefOptions& options() const { return options_; }

 private:
  float Sites(const raytrace::Vec3& p, raytrace::Vec3* grad) const;
  float SiteHeight(const Site& s, const raytrace::Vec3& p, raytrace::Vec3* grad) const;
  float PalmLines(const raytrace::Vec3& p, raytrace::Vec3* grad) const;
  float Noise(const raytrace::Vec3& p, raytrace::Vec3* grad) const;

  SkinReliefOptions options_;
  std::vector<Site> sites_;
  // Each digit's sites [begin, end) and a sphere (centre, squared radius, m²) holding all that
  // they reach, so that a point away from a digit skips its sites at one test.
  struct Digit {
    raytrace::Vec3 centre;
    float radius2 = 0;
    size_t begin = 0, end = 0;
  };
  std::vector<Digit> digits_;
  // The palm's frame: origin at the wrist, unit across (toward the little finger), along
  // (toward the fingers) and back (dorsal) axes; the index and little MCPs' across coordinates
  // and the palm's length (m).
  raytrace::Vec3 palm_origin_, palm_across_, palm_along_, palm_back_;
  float palm_u0_ = 0, palm_u1_ = 0, palm_length_ = 0;
  // The palm's lines as polylines in (across, along) coordinates (m).
  std::vector<std::vector<Eigen::Vector2f>> lines_;
};

}  // namespace ph::scene
