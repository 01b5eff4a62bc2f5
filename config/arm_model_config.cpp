// TOML → ArmModelOptions: every key checked, every error located in its file.
#include "config/arm_model_config.h"

#include <toml++/toml.h>

#include <fstream>
#include <set>
#include <sstream>

#include "core/error.h"

namespace ph::config {
namespace {

using solver::ArmModelOptions;

constexpr int kMaxBaseDepth = 8;
constexpr const char* kFingerNames[] = {"index", "middle", "ring", "little"};

SourceLocation Where(const toml::source_region& region, const std::string& file) {
  return {file, static_cast<int>(region.begin.line), static_cast<int>(region.begin.column)};
}

// Reads the keys of one table; each key read is marked, Finish() rejects the rest.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string file, std::string prefix)
      : table_(table), file_(std::move(file)), prefix_(std::move(prefix)) {}

  void Number(std::string_view key, double* out) {
    const toml::node* node = Use(key);
    if (node == nullptr) return;
    if (const auto* i = node->as_integer()) {
      *out = static_cast<double>(i->get());
    } else if (const auto* f = node->as_floating_point()) {
      *out = f->get();
    } else {
      throw Error(Where(node->source(), file_), prefix_ + std::string(key) + " must be a number");
    }
  }

  // Returns false when the key is absent.
  bool String(std::string_view key, std::string* out) {
    const toml::node* node = Use(key);
    if (node == nullptr) return false;
    const auto* s = node->as_string();
    if (s == nullptr) {
      throw Error(Where(node->source(), file_), prefix_ + std::string(key) + " must be a string");
    }
    *out = s->get();
    return true;
  }

  // Calls read(reader) for a sub-table when present.
  template <typename Read>
  void Table(std::string_view key, Read&& read) {
    const toml::node* node = Use(key);
    if (node == nullptr) return;
    const auto* t = node->as_table();
    if (t == nullptr) {
      throw Error(Where(node->source(), file_), prefix_ + std::string(key) + " must be a table");
    }
    TableReader sub(*t, file_, prefix_ + std::string(key) + ".");
    read(sub);
    sub.Finish();
  }

  void Finish() const {
    for (auto&& [key, node] : table_) {
      if (used_.count(std::string(key.str())) == 0) {
        throw Error(Where(key.source(), file_),
                    "unknown key '" + prefix_ + std::string(key.str()) +
                        "'; see config/hand/default.toml for the keys an arm model takes");
      }
    }
  }

  SourceLocation where() const { return Where(table_.source(), file_); }
  const std::string& file() const { return file_; }

 private:
  const toml::node* Use(std::string_view key) {
    used_.insert(std::string(key));
    return table_.get(key);
  }

  const toml::table& table_;
  std::string file_;
  std::string prefix_;
  std::set<std::string> used_;
};

void ReadJoint(TableReader& r, const std::string& name, solver::JointParameters* p) {
  r.Number("lower_deg", &p->lower_deg);
  r.Number("upper_deg", &p->upper_deg);
  r.Number("rest_deg", &p->rest_deg);
  r.Number("sigma_deg", &p->sigma_deg);
  r.Number("weight", &p->weight);
  if (!(p->lower_deg < p->upper_deg) || !(p->rest_deg >= p->lower_deg) ||
      !(p->rest_deg <= p->upper_deg) || !(p->sigma_deg > 0.0) || !(p->weight > 0.0)) {
    throw Error(r.where(), "joint " + name +
                               " needs lower_deg < upper_deg, rest_deg between them, and "
                               "positive sigma_deg and weight");
  }
}

void ReadFile(const std::filesystem::path& path, int depth, ArmModelOptions* options);

void ReadDocument(std::string_view text, const std::string& source_name,
                  const std::filesystem::path& base_dir, int depth, ArmModelOptions* o) {
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw Error(Where(e.source(), source_name), std::string(e.description()));
  }
  TableReader r(root, source_name, "");

  // The base file first, so this file's keys override it.
  std::string base;
  if (r.String("base", &base)) {
    if (depth >= kMaxBaseDepth) {
      throw Error(Where(root.get("base")->source(), source_name),
                  "base files nest too deeply (a cycle?)");
    }
    ReadFile(base_dir / base, depth + 1, o);
  }

  r.Number("hand_length_mm", &o->hand_length_mm);
  r.Number("hand_breadth_ratio", &o->hand_breadth_ratio);
  r.Number("stature_m", &o->stature_m);
  std::string covariance;
  if (r.String("prior_covariance", &covariance)) {
    if (covariance == "anatomical") {
      o->prior_covariance = solver::PriorCovariance::kAnatomical;
    } else if (covariance == "identity") {
      o->prior_covariance = solver::PriorCovariance::kIdentity;
    } else {
      throw Error(Where(root.get("prior_covariance")->source(), source_name),
                  "prior_covariance must be \"anatomical\" or \"identity\"");
    }
  }
  r.Table("arm", [&](TableReader& t) {
    t.Number("upper_arm_ratio", &o->upper_arm_ratio);
    t.Number("forearm_ratio", &o->forearm_ratio);
  });
  r.Table("pad", [&](TableReader& t) {
    t.Number("back_ratio", &o->pad_back_ratio);
    t.Number("depth_ratio", &o->pad_depth_ratio);
  });
  r.Table("placement", [&](TableReader& t) {
    solver::ShoulderPlacementOptions& p = o->placement;
    t.Number("centre_x_m", &p.centre_x_m);
    t.Number("bench_distance_m", &p.bench_distance_m);
    t.Number("bench_height_m", &p.bench_height_m);
    t.Number("keyboard_height_m", &p.keyboard_height_m);
    t.Number("seated_shoulder_height_ratio", &p.seated_shoulder_height_ratio);
    t.Number("shoulder_half_breadth_ratio", &p.shoulder_half_breadth_ratio);
  });
  r.Table("thumb", [&](TableReader& t) {
    solver::ThumbGeometry& g = o->thumb;
    t.Number("cmc_distal_ratio", &g.cmc_distal_ratio);
    t.Number("cmc_radial_ratio", &g.cmc_radial_ratio);
    t.Number("cmc_palmar_ratio", &g.cmc_palmar_ratio);
    t.Number("yaw_deg", &g.yaw_deg);
    t.Number("pitch_deg", &g.pitch_deg);
    t.Number("roll_deg", &g.roll_deg);
    t.Number("cmc_axis_offset_ratio", &g.cmc_axis_offset_ratio);
    t.Number("metacarpal_ratio", &g.metacarpal_ratio);
    t.Number("proximal_ratio", &g.proximal_ratio);
    t.Number("distal_ratio", &g.distal_ratio);
  });
  r.Table("fingers", [&](TableReader& fingers) {
    for (int k = 0; k < 4; ++k) {
      fingers.Table(kFingerNames[k], [&](TableReader& t) {
        solver::FingerGeometry& g = o->fingers[k];
        t.Number("metacarpal_ratio", &g.metacarpal_ratio);
        t.Number("proximal_ratio", &g.proximal_ratio);
        t.Number("middle_ratio", &g.middle_ratio);
        t.Number("distal_ratio", &g.distal_ratio);
        t.Number("mcp_offset_ratio", &g.mcp_offset_ratio);
        t.Number("fan_deg", &g.fan_deg);
        t.Number("rest_spread_deg", &g.rest_spread_deg);
        t.Number("arch_deg", &g.arch_deg);
      });
    }
  });
  r.Table("joints", [&](TableReader& joints) {
    for (int j = 0; j < solver::kNumJoints; ++j) {
      const std::string name(solver::kJointNames[j]);
      joints.Table(name, [&](TableReader& t) { ReadJoint(t, name, &o->joints[j]); });
    }
  });
  r.Finish();

  for (auto [value, key] :
       {std::pair{o->hand_length_mm, "hand_length_mm"}, std::pair{o->stature_m, "stature_m"},
        std::pair{o->hand_breadth_ratio, "hand_breadth_ratio"}}) {
    if (!(value > 0.0)) {
      const toml::node* node = root.get(key);
      throw Error(node ? Where(node->source(), source_name) : SourceLocation{source_name},
                  std::string(key) + " must be positive");
    }
  }
}

void ReadFile(const std::filesystem::path& path, int depth, ArmModelOptions* options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(SourceLocation{path.string()}, "cannot open the arm model file");
  std::ostringstream text;
  text << in.rdbuf();
  ReadDocument(text.str(), path.string(), path.parent_path(), depth, options);
}

}  // namespace

solver::ArmModelOptions LoadArmModelOptions(const std::filesystem::path& path) {
  ArmModelOptions options;
  ReadFile(path, 0, &options);
  return options;
}

solver::ArmModelOptions ParseArmModelOptions(std::string_view text, const std::string& source_name,
                                             const std::filesystem::path& base_dir) {
  ArmModelOptions options;
  ReadDocument(text, source_name, base_dir, 0, &options);
  return options;
}

}  // namespace ph::config
