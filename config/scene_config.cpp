// TOML ↔ SceneOptions: one list of keys (the Visit functions) drives both the reader, which
// checks every key and locates every error in its file, and the writer.
#include "config/scene_config.h"

#include <toml++/toml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <utility>

#include "core/error.h"

namespace ph::config {
namespace {

using raytrace::MaterialKind;
using raytrace::Vec3;
using scene::TextureSpec;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kLength = 1e-6;  // the smallest length a "positive length" key takes, m

constexpr std::pair<const char*, MaterialKind> kMaterialKinds[] = {
    {"diffuse", MaterialKind::kDiffuse},       {"conductor", MaterialKind::kConductor},
    {"dielectric", MaterialKind::kDielectric}, {"thin-dielectric", MaterialKind::kThinDielectric},
    {"coated", MaterialKind::kCoated},         {"skin", MaterialKind::kSkin}};
constexpr std::pair<const char*, TextureSpec::Kind> kTextureKinds[] = {
    {"none", TextureSpec::Kind::kNone},  {"noise", TextureSpec::Kind::kNoise},
    {"wood", TextureSpec::Kind::kWood},  {"image", TextureSpec::Kind::kImage},
    {"skin", TextureSpec::Kind::kSkin},  {"nail", TextureSpec::Kind::kNail},
    {"cloth", TextureSpec::Kind::kCloth}};

SourceLocation Where(const toml::source_region& region, const std::string& file) {
  return {file, static_cast<int>(region.begin.line), static_cast<int>(region.begin.column)};
}

std::string Range(double lo, double hi) {
  std::ostringstream s;
  s << "[" << lo << ", " << hi << "]";
  return s.str();
}

// Reads the keys of one table into the options; each key read is marked, Finish() rejects
// the rest.
class Reader {
 public:
  // `keys_file` is the bundled file an unknown key's message points to.
  Reader(const toml::table& table, std::string file, std::string prefix,
         std::filesystem::path base_dir,
         std::string keys_file = "config/scene/default.toml for the keys a scene file takes")
      : table_(table),
        file_(std::move(file)),
        prefix_(std::move(prefix)),
        base_dir_(std::move(base_dir)),
        keys_file_(std::move(keys_file)) {}

  void Number(std::string_view key, double* out, double lo, double hi) {
    const toml::node* node = Use(key);
    if (node == nullptr) return;
    *out = NumberOf(*node, key, lo, hi);
  }
  void Number(std::string_view key, float* out, double lo, double hi) {
    double v = *out;
    Number(key, &v, lo, hi);
    *out = static_cast<float>(v);
  }
  void Integer(std::string_view key, int* out, int lo, int hi) {
    const toml::node* node = Use(key);
    if (node == nullptr) return;
    const auto* i = node->as_integer();
    if (i == nullptr || i->get() < lo || i->get() > hi) {
      Fail(*node, std::string(key) + " must be an integer in " + Range(lo, hi));
    }
    *out = static_cast<int>(i->get());
  }
  void Bool(std::string_view key, bool* out) {
    const toml::node* node = Use(key);
    if (node == nullptr) return;
    const auto* b = node->as_boolean();
    if (b == nullptr) Fail(*node, std::string(key) + " must be true or false");
    *out = b->get();
  }
  // A file name; relative ones are taken relative to the config file's folder.
  void Path(std::string_view key, std::string* out) {
    const toml::node* node = Use(key);
    if (node == nullptr) return;
    const auto* s = node->as_string();
    if (s == nullptr) Fail(*node, std::string(key) + " must be a string (a file name)");
    const std::filesystem::path p(s->get());
    *out = p.empty() || p.is_absolute() ? p.string() : (base_dir_ / p).string();
  }
  // Three numbers [x, y, z] or [r, g, b].
  void Triple(std::string_view key, Vec3* out, double lo, double hi) {
    const toml::node* node = Use(key);
    if (node == nullptr) return;
    const auto* a = node->as_array();
    if (a == nullptr || a->size() != 3) {
      Fail(*node, std::string(key) + " must be an array of three numbers");
    }
    for (int i = 0; i < 3; ++i)
      (*out)[i] = static_cast<float>(NumberOf(*a->get(i), key, lo, hi));
  }
  template <typename E, size_t N>
  void Enum(std::string_view key, E* out, const std::pair<const char*, E> (&names)[N]) {
    const toml::node* node = Use(key);
    if (node == nullptr) return;
    std::string choices;
    for (const auto& [name, value] : names) {
      if (node->as_string() != nullptr && node->as_string()->get() == name) {
        *out = value;
        return;
      }
      choices += std::string(choices.empty() ? "" : ", ") + "\"" + name + "\"";
    }
    Fail(*node, std::string(key) + " must be one of " + choices);
  }
  template <typename Visit>
  void Table(std::string_view key, Visit&& visit) {
    const toml::node* node = Use(key);
    if (node == nullptr) return;
    const auto* t = node->as_table();
    if (t == nullptr) Fail(*node, std::string(key) + " must be a table");
    Reader sub(*t, file_, prefix_ + std::string(key) + ".", base_dir_, keys_file_);
    visit(sub);
    sub.Finish();
  }
  // Runs a check of the values read so far; its ph::Error gets this table's location.
  template <typename Check>
  void Validate(Check&& check) const {
    try {
      check();
    } catch (const Error& e) {
      const std::string table = prefix_.empty() ? "" : prefix_.substr(0, prefix_.size() - 1) + ": ";
      throw Error(Where(table_.source(), file_), table + e.message());
    }
  }
  void Finish() const {
    for (auto&& [key, node] : table_) {
      if (used_.count(std::string(key.str())) == 0) {
        throw Error(Where(key.source(), file_),
                    "unknown key '" + prefix_ + std::string(key.str()) + "'; see " + keys_file_);
      }
    }
  }

 private:
  const toml::node* Use(std::string_view key) {
    used_.insert(std::string(key));
    return table_.get(key);
  }
  double NumberOf(const toml::node& node, std::string_view key, double lo, double hi) const {
    double v = 0;
    if (const auto* i = node.as_integer()) {
      v = static_cast<double>(i->get());
    } else if (const auto* f = node.as_floating_point()) {
      v = f->get();
    } else {
      Fail(node, std::string(key) + " must be a number");
    }
    if (!(v >= lo && v <= hi)) Fail(node, std::string(key) + " must lie in " + Range(lo, hi));
    return v;
  }
  [[noreturn]] void Fail(const toml::node& node, const std::string& what) const {
    throw Error(Where(node.source(), file_), prefix_ + what);
  }

  const toml::table& table_;
  std::string file_;
  std::string prefix_;
  std::filesystem::path base_dir_;
  std::string keys_file_;
  std::set<std::string> used_;
};

// A float as the double with the float's shortest decimal form, so that 0.8f is written as
// 0.8 and read back as 0.8f.
double Shortest(float v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  double d = 0;
  std::from_chars(buf, r.ptr, d);
  return d;
}

// Writes the same keys into a TOML table.
class Writer {
 public:
  explicit Writer(toml::table* table) : table_(table) {}
  void Number(std::string_view key, const double* v, double, double) {
    table_->insert_or_assign(key, *v);
  }
  void Number(std::string_view key, const float* v, double, double) {
    table_->insert_or_assign(key, Shortest(*v));
  }
  void Integer(std::string_view key, const int* v, int, int) {
    table_->insert_or_assign(key, static_cast<int64_t>(*v));
  }
  void Bool(std::string_view key, const bool* v) { table_->insert_or_assign(key, *v); }
  void Path(std::string_view key, const std::string* v) { table_->insert_or_assign(key, *v); }
  void Triple(std::string_view key, const Vec3* v, double, double) {
    table_->insert_or_assign(key, toml::array{Shortest(v->x), Shortest(v->y), Shortest(v->z)});
  }
  template <typename E, size_t N>
  void Enum(std::string_view key, const E* v, const std::pair<const char*, E> (&names)[N]) {
    for (const auto& [name, value] : names) {
      if (value == *v) table_->insert_or_assign(key, std::string(name));
    }
  }
  template <typename Visit>
  void Table(std::string_view key, Visit&& visit) {
    toml::table sub;
    Writer w(&sub);
    visit(w);
    table_->insert_or_assign(key, std::move(sub));
  }
  template <typename Check>
  void Validate(Check&&) const {}

 private:
  toml::table* table_;
};

// The keys. Io is Reader (T = X) or Writer (T = const X).

template <typename Io, typename T>
void VisitTexture(Io& io, T& t) {
  io.Enum("kind", &t.kind, kTextureKinds);
  switch (t.kind) {
    case TextureSpec::Kind::kNone:
      break;
    case TextureSpec::Kind::kNoise:
      io.Triple("a", &t.a, 0, 1);
      io.Triple("b", &t.b, 0, 1);
      io.Number("frequency_per_m", &t.frequency_per_m, 1e-3, 1e6);
      io.Integer("octaves", &t.octaves, 1, 12);
      break;
    case TextureSpec::Kind::kWood:
      io.Triple("light", &t.a, 0, 1);
      io.Triple("dark", &t.b, 0, 1);
      io.Triple("center_m", &t.center, -kInf, kInf);
      io.Number("ring_spacing_m", &t.ring_spacing_m, kLength, 1);
      break;
    case TextureSpec::Kind::kImage:
      io.Path("path", &t.path);
      break;
    case TextureSpec::Kind::kSkin:
      io.Triple("flushed", &t.a, 0, 1);
      io.Triple("palm_color", &t.b, 0, 1);
      io.Number("frequency_per_m", &t.frequency_per_m, 1e-3, 1e6);
      io.Integer("octaves", &t.octaves, 1, 12);
      io.Number("knuckle_radius_m", &t.knuckle_radius_m, kLength, 0.1);
      io.Number("fingertip_radius_m", &t.fingertip_radius_m, kLength, 0.1);
      io.Number("mottle", &t.mottle, 0, 1);
      io.Number("palm", &t.palm, 0, 1);
      io.Number("roughness_variation", &t.roughness_variation, 0, 1);
      break;
    case TextureSpec::Kind::kNail:
      io.Triple("free_edge", &t.a, 0, 1);
      io.Triple("lunula", &t.b, 0, 1);
      io.Number("lunula_end", &t.lunula_end, 0, 1);
      io.Number("free_edge_start", &t.free_edge_start, 0, 1);
      break;
    case TextureSpec::Kind::kCloth:
      io.Triple("light", &t.a, 0, 1);
      io.Triple("dark", &t.b, 0, 1);
      io.Number("thread_pitch_m", &t.thread_pitch_m, kLength, 0.05);
      io.Number("weave_depth", &t.weave_depth, 0, 1);
      io.Number("heather", &t.heather, 0, 1);
      io.Number("frequency_per_m", &t.frequency_per_m, 1e-3, 1e6);
      io.Integer("octaves", &t.octaves, 1, 12);
      break;
  }
}

template <typename Io, typename T>
void VisitMaterial(Io& io, T& m) {
  io.Enum("kind", &m.kind, kMaterialKinds);
  io.Triple("base_color", &m.base_color, 0, 1);
  io.Table("texture", [&](auto& t) { VisitTexture(t, m.texture); });
  io.Number("roughness", &m.roughness, 0, 1);
  io.Number("ior", &m.ior, 1, 4);
  io.Triple("emission", &m.emission, 0, kInf);
  io.Validate([&] { raytrace::Material check(scene::MakeMaterialParams(m)); });
}

template <typename Io, typename T>
void VisitSkinRelief(Io& io, T& r) {
  io.Bool("enabled", &r.enabled);
  io.Number("dorsal_depth_m", &r.dorsal_depth_m, 0, 0.001);
  io.Number("dorsal_width_m", &r.dorsal_width_m, 0.0001, 0.005);
  io.Integer("dorsal_count", &r.dorsal_count, 0, 6);
  io.Number("dorsal_spacing_m", &r.dorsal_spacing_m, 0.00005, 0.005);
  io.Number("mcp_depth_m", &r.mcp_depth_m, 0, 0.001);
  io.Integer("mcp_count", &r.mcp_count, 0, 6);
  io.Number("palmar_depth_m", &r.palmar_depth_m, 0, 0.001);
  io.Number("palmar_width_m", &r.palmar_width_m, 0.0001, 0.005);
  io.Number("palm_line_depth_m", &r.palm_line_depth_m, 0, 0.001);
  io.Number("palm_line_width_m", &r.palm_line_width_m, 0.0001, 0.005);
  io.Number("pore_depth_m", &r.pore_depth_m, 0, 0.001);
  io.Number("pore_size_m", &r.pore_size_m, 0.00005, 0.005);
  io.Number("fine_depth_m", &r.fine_depth_m, 0, 0.001);
  io.Number("fine_size_m", &r.fine_size_m, 0.00005, 0.005);
  io.Number("cavity_darkening", &r.cavity_darkening, 0, 1);
  io.Validate([&] { scene::ValidateSkinRelief(r); });
}

template <typename Io, typename T>
void VisitPiano(Io& io, T& p) {
  io.Number("white_bevel_m", &p.white_bevel_m, 0, 0.005);
  io.Number("black_bevel_m", &p.black_bevel_m, 0, 0.005);
  io.Integer("bevel_segments", &p.bevel_segments, 1, 16);
  io.Number("black_front_slope_m", &p.black_front_slope_m, 0, 0.01);
  io.Number("key_bed_gap_m", &p.key_bed_gap_m, 0, 0.05);
  io.Number("key_bed_thickness_m", &p.key_bed_thickness_m, kLength, 0.5);
  io.Number("key_slip_top_m", &p.key_slip_top_m, -0.2, 0);
  io.Number("key_slip_height_m", &p.key_slip_height_m, kLength, 0.5);
  io.Number("key_slip_depth_m", &p.key_slip_depth_m, kLength, 0.5);
  io.Number("key_slip_gap_m", &p.key_slip_gap_m, 0, 0.05);
  io.Number("cheek_width_m", &p.cheek_width_m, kLength, 0.5);
  io.Number("cheek_height_m", &p.cheek_height_m, kLength, 0.5);
  io.Number("cheek_gap_m", &p.cheek_gap_m, 0, 0.05);
  io.Number("cheek_bevel_m", &p.cheek_bevel_m, 0, 0.05);
  io.Number("felt_gap_m", &p.felt_gap_m, 0, 0.05);
  io.Number("felt_thickness_m", &p.felt_thickness_m, kLength, 0.1);
  io.Number("felt_height_m", &p.felt_height_m, kLength, 0.2);
  io.Number("name_board_height_m", &p.name_board_height_m, kLength, 0.5);
  io.Number("name_board_thickness_m", &p.name_board_thickness_m, kLength, 0.2);
  io.Number("fallboard_height_m", &p.fallboard_height_m, kLength, 1);
  io.Number("fallboard_thickness_m", &p.fallboard_thickness_m, kLength, 0.2);
  io.Number("fallboard_tilt_deg", &p.fallboard_tilt_deg, -45, 45);
  io.Number("case_depth_m", &p.case_depth_m, kLength, 5);
  io.Number("case_height_m", &p.case_height_m, kLength, 1);
  io.Number("case_bevel_m", &p.case_bevel_m, 0, 0.05);
  io.Number("case_bottom_m", &p.case_bottom_m, -2, 0);
  io.Number("bentside_start_m", &p.bentside_start_m, kLength, 5);
  io.Number("tail_width_m", &p.tail_width_m, kLength, 5);
  io.Number("rim_thickness_m", &p.rim_thickness_m, kLength, 0.5);
  io.Number("plate_depth_m", &p.plate_depth_m, kLength, 1);
  io.Number("lid_angle_deg", &p.lid_angle_deg, 0, 60);
  io.Number("lid_thickness_m", &p.lid_thickness_m, kLength, 0.2);
  io.Number("lid_front_m", &p.lid_front_m, 0, 5);
  io.Bool("music_desk", &p.music_desk);
  io.Number("desk_width_m", &p.desk_width_m, kLength, 2);
  io.Number("desk_height_m", &p.desk_height_m, kLength, 1);
  io.Number("desk_thickness_m", &p.desk_thickness_m, kLength, 0.1);
  io.Number("desk_tilt_deg", &p.desk_tilt_deg, -45, 60);
  io.Number("desk_setback_m", &p.desk_setback_m, 0, 1);
  io.Number("leg_length_m", &p.leg_length_m, 0, 2);
  io.Number("leg_width_m", &p.leg_width_m, kLength, 0.5);
  io.Bool("strings", &p.strings);
  io.Number("string_height_m", &p.string_height_m, kLength, 0.5);
  io.Number("steel_diameter_m", &p.steel_diameter_m, kLength, 0.01);
  io.Number("wound_diameter_m", &p.wound_diameter_m, kLength, 0.02);
  io.Integer("lowest_bichord_pitch", &p.lowest_bichord_pitch, 21, 109);
  io.Integer("lowest_trichord_pitch", &p.lowest_trichord_pitch, 21, 109);
  io.Number("pin_setback_m", &p.pin_setback_m, kLength, 1);
  io.Number("pin_diameter_m", &p.pin_diameter_m, kLength, 0.02);
  io.Number("pin_height_m", &p.pin_height_m, kLength, 0.2);
  io.Number("damper_setback_m", &p.damper_setback_m, kLength, 2);
  io.Integer("highest_damped_pitch", &p.highest_damped_pitch, 20, 108);
  io.Table("ivory", [&](auto& t) { VisitMaterial(t, p.ivory); });
  io.Table("ebony", [&](auto& t) { VisitMaterial(t, p.ebony); });
  io.Table("lacquer", [&](auto& t) { VisitMaterial(t, p.lacquer); });
  io.Table("felt", [&](auto& t) { VisitMaterial(t, p.felt); });
  io.Table("key_bed", [&](auto& t) { VisitMaterial(t, p.key_bed); });
  io.Table("plate", [&](auto& t) { VisitMaterial(t, p.plate); });
  io.Table("steel", [&](auto& t) { VisitMaterial(t, p.steel); });
  io.Table("copper", [&](auto& t) { VisitMaterial(t, p.copper); });
  io.Table("damper", [&](auto& t) { VisitMaterial(t, p.damper); });
  io.Validate([&] { scene::ValidatePianoOptions(p); });
}

template <typename Io, typename T>
void VisitSoftbox(Io& io, T& b) {
  io.Bool("enabled", &b.enabled);
  io.Triple("centre_m", &b.centre_m, -100, 100);
  io.Triple("aim_m", &b.aim_m, -100, 100);
  io.Number("width_m", &b.width_m, kLength, 100);
  io.Number("height_m", &b.height_m, kLength, 100);
  io.Triple("radiance", &b.radiance, 0, 1e6);
  io.Validate([&] {
    const Vec3 d = b.aim_m - b.centre_m;
    if (!(raytrace::Length(d) > 1e-6f)) throw Error("centre_m and aim_m must differ");
  });
}

template <typename Io, typename T>
void VisitStudio(Io& io, T& s) {
  io.Number("exposure_stops", &s.exposure_stops, -20, 20);
  io.Table("key", [&](auto& t) { VisitSoftbox(t, s.key); });
  io.Table("fill", [&](auto& t) { VisitSoftbox(t, s.fill); });
  io.Table("rim", [&](auto& t) { VisitSoftbox(t, s.rim); });
  io.Table("environment", [&](auto& t) {
    t.Path("map", &s.environment.map);
    t.Number("scale", &s.environment.scale, 0, 1e6);
    t.Triple("zenith", &s.environment.zenith, 0, 1e6);
    t.Triple("horizon", &s.environment.horizon, 0, 1e6);
    t.Triple("ground", &s.environment.ground, 0, 1e6);
  });
  io.Table("floor", [&](auto& t) {
    t.Bool("enabled", &s.floor_enabled);
    t.Number("y_m", &s.floor_y_m, -10, 0);
    t.Table("material", [&](auto& m) { VisitMaterial(m, s.floor); });
  });
}

template <typename Io, typename T>
void VisitPreset(Io& io, T& p) {
  io.Number("azimuth_deg", &p.azimuth_deg, -360, 360);
  io.Number("elevation_deg", &p.elevation_deg, -88, 88);
  io.Number("fov_y_deg", &p.fov_y_deg, 2, 160);
  io.Number("margin", &p.margin, 0, 0.45);
  io.Number("reach_toward_player_m", &p.reach_toward_player_m, 0, 2);
  io.Number("reach_above_m", &p.reach_above_m, 0, 2);
  io.Number("aperture_radius_m", &p.aperture_radius_m, 0, 0.1);
  io.Number("min_distance_m", &p.min_distance_m, 0, 100);
  io.Number("max_distance_m", &p.max_distance_m, 0, 100);
  io.Number("reach_behind_m", &p.reach_behind_m, 0, 3);
  io.Validate([&] {
    if (p.max_distance_m < p.min_distance_m) throw Error("max_distance_m < min_distance_m");
  });
}

template <typename Io, typename T>
void VisitCameras(Io& io, T& c) {
  io.Integer("margin_semitones", &c.margin_semitones, 0, 87);
  io.Integer("closeup_span_semitones", &c.closeup_span_semitones, 0, 87);
  io.Table("overhead", [&](auto& t) { VisitPreset(t, c.overhead); });
  io.Table("player", [&](auto& t) { VisitPreset(t, c.player); });
  io.Table("side", [&](auto& t) { VisitPreset(t, c.side); });
  io.Table("closeup-right", [&](auto& t) { VisitPreset(t, c.closeup_right); });
}

template <typename Io, typename T>
void VisitScene(Io& io, T& o) {
  io.Table("piano", [&](auto& t) { VisitPiano(t, o.piano); });
  io.Table("studio", [&](auto& t) { VisitStudio(t, o.studio); });
  io.Table("cameras", [&](auto& t) { VisitCameras(t, o.cameras); });
  io.Table("player", [&](auto& t) {
    t.Table("skin", [&](auto& m) {
      VisitMaterial(m, o.skin);
      m.Table("relief", [&](auto& r) { VisitSkinRelief(r, o.skin_relief); });
    });
    t.Table("nail", [&](auto& m) { VisitMaterial(m, o.nail); });
    t.Table("sleeve", [&](auto& m) { VisitMaterial(m, o.sleeve); });
  });
}

constexpr std::pair<const char*, RenderPreset::Skin> kSkinModels[] = {
    {"subsurface", RenderPreset::Skin::kSubsurface}, {"surface", RenderPreset::Skin::kSurface}};

constexpr std::pair<const char*, RenderPreset::AdaptiveError> kAdaptiveErrors[] = {
    {"beauty", RenderPreset::AdaptiveError::kBeauty},
    {"denoised", RenderPreset::AdaptiveError::kDenoised},
    {"denoised_cv", RenderPreset::AdaptiveError::kDenoisedCrossValidated}};

template <typename Io, typename T>
void VisitRenderPreset(Io& io, T& p) {
  io.Integer("width", &p.width, 1, 16384);
  io.Integer("height", &p.height, 1, 16384);
  io.Integer("spp", &p.spp, 1, 1 << 16);
  io.Integer("max_depth", &p.max_depth, 1, 64);
  io.Number("fps", &p.fps, 1, 240);
  io.Bool("denoise", &p.denoise);
  io.Bool("denoise_regression", &p.denoise_regression);
  io.Enum("skin", &p.skin, kSkinModels);
  io.Number("shutter_deg", &p.shutter_deg, 0, 360);
  io.Integer("shutter_steps", &p.shutter_steps, 1, 129);
  io.Table("adaptive", [&](auto& a) {
    a.Bool("enabled", &p.adaptive.enabled);
    a.Integer("min_spp", &p.adaptive.min_spp, 1, 1 << 20);
    a.Number("target_relative_error", &p.adaptive.target_relative_error, 1e-6, 10);
    a.Number("dark_floor", &p.adaptive.dark_floor, 0, 1e6);
    a.Number("mean_spp", &p.adaptive.mean_spp, 0, 1 << 16);
    a.Enum("error", &p.adaptive_error, kAdaptiveErrors);
  });
  io.Validate([&] {
    if (p.adaptive.enabled && p.adaptive.min_spp > p.spp)
      throw Error("adaptive.min_spp must not exceed spp");
    if (p.adaptive.enabled && p.adaptive.mean_spp != 0 &&
        !(p.adaptive.mean_spp >= p.adaptive.min_spp && p.adaptive.mean_spp <= p.spp))
      throw Error("adaptive.mean_spp must be 0 or lie in [adaptive.min_spp, spp]");
    if (p.adaptive.enabled && p.adaptive_error != RenderPreset::AdaptiveError::kBeauty &&
        !(p.denoise && p.denoise_regression))
      throw Error("adaptive.error \"denoised\" needs denoise and denoise_regression");
  });
}

}  // namespace

scene::SceneOptions ParseSceneOptions(std::string_view text, const std::string& source_name,
                                      const std::filesystem::path& base_dir) {
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw Error(Where(e.source(), source_name), std::string(e.description()));
  }
  scene::SceneOptions options = DefaultSceneOptions();
  Reader reader(root, source_name, "", base_dir);
  VisitScene(reader, options);
  reader.Finish();
  return options;
}

scene::SceneOptions LoadSceneOptions(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(SourceLocation{path.string()}, "cannot open the scene config file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseSceneOptions(text.str(), path.string(), path.parent_path());
}

scene::SceneOptions DefaultSceneOptions() {
  return scene::SceneOptions{};
}

std::string SceneOptionsToToml(const scene::SceneOptions& options) {
  toml::table root;
  Writer writer(&root);
  VisitScene(writer, options);
  std::ostringstream out;
  out << root << "\n";
  return out.str();
}

RenderPresets ParseRenderPresets(std::string_view text, const std::string& source_name) {
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw Error(Where(e.source(), source_name), std::string(e.description()));
  }
  RenderPresets presets = DefaultRenderPresets();
  const RenderPreset fresh = presets.at("preview");
  Reader reader(root, source_name, "", ".",
                "config/render/presets.toml for the keys a preset takes");
  for (auto&& [key, node] : root) {
    const std::string name(key.str());
    if (node.as_table() == nullptr)
      throw Error(Where(node.source(), source_name),
                  "'" + name + "' must be a table: [" + name + "] and the preset's keys");
    RenderPreset& preset = presets.try_emplace(name, fresh).first->second;
    reader.Table(name, [&](auto& t) { VisitRenderPreset(t, preset); });
  }
  reader.Finish();
  return presets;
}

RenderPresets LoadRenderPresets(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(SourceLocation{path.string()}, "cannot open the render presets file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseRenderPresets(text.str(), path.string());
}

RenderPresets DefaultRenderPresets() {
  using Skin = RenderPreset::Skin;
  RenderPreset test;
  test.width = 64;
  test.height = 36;
  test.spp = 2;
  test.max_depth = 3;
  test.fps = 10;
  RenderPreset preview;
  preview.width = 480;
  preview.height = 270;
  preview.spp = 2;
  preview.max_depth = 3;
  preview.fps = 30;
  preview.denoise = true;
  preview.denoise_regression = false;
  preview.skin = Skin::kSurface;
  RenderPreset film;
  film.width = 1920;
  film.height = 1080;
  film.spp = 24;
  film.max_depth = 8;
  film.fps = 30;
  film.denoise = true;
  film.shutter_deg = 180;
  film.shutter_steps = 5;
  // The film's frame with its samples where the denoised frame is still wrong: 42 a pixel on
  // average from 16 (at most 1024); see config/render/presets.toml for what it costs and gives.
  RenderPreset film_adaptive = film;
  film_adaptive.spp = 1024;
  film_adaptive.adaptive.enabled = true;
  film_adaptive.adaptive.min_spp = 16;
  film_adaptive.adaptive.mean_spp = 42;
  film_adaptive.adaptive.dark_floor = 0.1f;
  film_adaptive.adaptive_error = RenderPreset::AdaptiveError::kDenoised;
  return {{"test", test}, {"preview", preview}, {"film", film}, {"film-adaptive", film_adaptive}};
}

std::string RenderPresetsToToml(const RenderPresets& presets) {
  toml::table root;
  Writer writer(&root);
  for (const auto& entry : presets)
    writer.Table(entry.first, [&](auto& t) { VisitRenderPreset(t, entry.second); });
  std::ostringstream out;
  out << root << "\n";
  return out.str();
}

}  // namespace ph::config
