// A line-oriented OBJ/MTL parser with file:line:col errors.
#include "raytrace/obj_loader.h"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>

#include "core/error.h"

namespace ph::raytrace {
namespace {

namespace fs = std::filesystem;

struct Token {
  std::string_view text;
  int column;
};

std::vector<Token> Tokenize(std::string_view line) {
  std::vector<Token> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r'))
      ++i;
    if (i >= line.size() || line[i] == '#') break;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r')
      ++i;
    out.push_back({line.substr(start, i - start), static_cast<int>(start) + 1});
  }
  return out;
}

class LineReader {
 public:
  explicit LineReader(const std::string& path) : path_(path), in_(path) {
    if (!in_) throw Error(SourceLocation{path}, "cannot open the file");
  }
  bool Next() {
    if (!std::getline(in_, text_)) return false;
    ++line_;
    tokens_ = Tokenize(text_);
    return true;
  }
  const std::vector<Token>& tokens() const { return tokens_; }
  [[noreturn]] void Fail(int column, const std::string& what) const {
    throw Error(SourceLocation{path_, line_, column}, what);
  }
  std::string Where(int column) const { return SourceLocation{path_, line_, column}.ToString(); }
  float Number(size_t i) const {
    if (i >= tokens_.size()) {
      Fail(static_cast<int>(text_.size()) + 1,
           "expected a number after '" + std::string(tokens_[0].text) + "'");
    }
    float v = 0;
    const auto& t = tokens_[i].text;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(v)) {
      Fail(tokens_[i].column, "'" + std::string(t) + "' is not a finite number");
    }
    return v;
  }
  Color Rgb(size_t first) const {
    const float r = Number(first);
    // "Kd 0.5" means grey.
    if (tokens_.size() == first + 1) return Color(r);
    return {r, Number(first + 1), Number(first + 2)};
  }
  std::string Rest(size_t i) const {
    if (i >= tokens_.size()) Fail(1, "expected a name");
    return std::string(tokens_.back().text);
  }

 private:
  std::string path_;
  std::ifstream in_;
  std::string text_;
  int line_ = 0;
  std::vector<Token> tokens_;
};

std::map<std::string, MtlValues> ReadMtl(const std::string& path) {
  LineReader r(path);
  std::map<std::string, MtlValues> out;
  MtlValues* cur = nullptr;
  while (r.Next()) {
    const auto& t = r.tokens();
    if (t.empty()) continue;
    const std::string_view key = t[0].text;
    if (key == "newmtl") {
      const std::string name = r.Rest(1);
      cur = &out[name];
      cur->name = name;
      continue;
    }
    if (!cur) r.Fail(t[0].column, "'" + std::string(key) + "' before any newmtl");
    if (key == "Kd")
      cur->kd = r.Rgb(1);
    else if (key == "Ks")
      cur->ks = r.Rgb(1);
    else if (key == "Ke")
      cur->ke = r.Rgb(1);
    else if (key == "Ns")
      cur->ns = r.Number(1);
    else if (key == "Ni")
      cur->ni = r.Number(1);
    else if (key == "d")
      cur->d = r.Number(1);
    else if (key == "Tr")
      cur->d = 1 - r.Number(1);
    else if (key == "illum")
      cur->illum = static_cast<int>(r.Number(1));
    else if (key == "map_Kd")
      cur->map_kd = (fs::path(path).parent_path() / r.Rest(1)).string();
    // Other statements (Ka, Tf, bump maps) do not change our materials.
  }
  return out;
}

struct VertexKey {
  int v, vt, vn;
  bool operator<(const VertexKey& o) const {
    return std::tie(v, vt, vn) < std::tie(o.v, o.vt, o.vn);
  }
};

struct MeshBuilder {
  TriangleMesh mesh;
  std::map<VertexKey, uint32_t> index;
  bool all_normals = true, any_uvs = false;
};

int ResolveIndex(const LineReader& r, std::string_view s, int column, size_t count,
                 const char* what) {
  int i = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), i);
  if (res.ec != std::errc() || res.ptr != s.data() + s.size() || i == 0) {
    r.Fail(column, "'" + std::string(s) + "' is not a valid " + what + " index");
  }
  const long resolved = i < 0 ? static_cast<long>(count) + i : i - 1;
  if (resolved < 0 || resolved >= static_cast<long>(count)) {
    r.Fail(column, std::string(what) + " index " + std::string(s) + " out of range (" +
                       std::to_string(count) + " defined)");
  }
  return static_cast<int>(resolved);
}

}  // namespace

MaterialParams ToMaterialParams(const MtlValues& m) {
  MaterialParams p;
  p.name = m.name;
  p.emission = Max(m.ke, Color(0));
  p.base_color = Min(Max(m.kd, Color(0)), Color(1));
  const float alpha = std::sqrt(2 / (std::max(m.ns, 0.0f) + 2));
  p.roughness = std::clamp(std::sqrt(alpha), 0.0f, 1.0f);
  p.ior = std::clamp(m.ni, 1.0f, 4.0f);
  if (!m.map_kd.empty()) p.base = LoadImageTexture(m.map_kd);
  const bool glass = (m.illum == 4 || m.illum == 6 || m.illum == 7 || m.d < 1) && m.ni > 1;
  if (glass) {
    p.kind = MaterialKind::kDielectric;
  } else if (MaxComponent(m.ks) > 0.01f && MaxComponent(m.kd) < 0.01f && m.map_kd.empty()) {
    p.kind = MaterialKind::kConductor;
    p.conductor_eta = EtaFromF0(m.ks);
    p.conductor_k = Color(0);
  } else if (MaxComponent(m.ks) > 0.01f) {
    p.kind = MaterialKind::kCoated;
    if (p.ior == 1) p.ior = 1.5f;
  } else {
    p.kind = MaterialKind::kDiffuse;
  }
  return p;
}

ObjScene LoadObj(const std::string& path) {
  LineReader r(path);
  std::vector<Vec3> v, vn;
  std::vector<Vec2> vt;
  std::map<std::string, MtlValues> library;
  std::map<std::string, int> material_ids;
  std::vector<MeshBuilder> builders;
  ObjScene out;
  int current = -1;
  auto use_material = [&](const std::string& name) {
    auto it = material_ids.find(name);
    if (it == material_ids.end()) {
      MtlValues m;
      m.name = name;
      if (auto l = library.find(name); l != library.end()) m = l->second;
      out.materials.push_back(ToMaterialParams(m));
      builders.emplace_back();
      builders.back().mesh.material = static_cast<int>(out.materials.size()) - 1;
      it = material_ids.emplace(name, static_cast<int>(builders.size()) - 1).first;
    }
    current = it->second;
  };
  while (r.Next()) {
    const auto& t = r.tokens();
    if (t.empty()) continue;
    const std::string_view key = t[0].text;
    if (key == "v") {
      v.push_back({r.Number(1), r.Number(2), r.Number(3)});
    } else if (key == "vn") {
      vn.push_back({r.Number(1), r.Number(2), r.Number(3)});
    } else if (key == "vt") {
      vt.push_back({r.Number(1), t.size() > 2 ? r.Number(2) : 0});
    } else if (key == "mtllib") {
      const auto lib = ReadMtl((fs::path(path).parent_path() / r.Rest(1)).string());
      library.insert(lib.begin(), lib.end());
    } else if (key == "usemtl") {
      use_material(r.Rest(1));
    } else if (key == "f") {
      if (t.size() < 4) r.Fail(t[0].column, "a face needs at least three vertices");
      if (current < 0) use_material("");
      MeshBuilder& b = builders[current];
      std::vector<uint32_t> face;
      for (size_t i = 1; i < t.size(); ++i) {
        const std::string_view s = t[i].text;
        const size_t s1 = s.find('/');
        const size_t s2 = s1 == std::string_view::npos ? s1 : s.find('/', s1 + 1);
        VertexKey k{ResolveIndex(r, s.substr(0, s1), t[i].column, v.size(), "vertex"), -1, -1};
        if (s1 != std::string_view::npos) {
          const auto tex = s.substr(s1 + 1, s2 == std::string_view::npos ? s2 : s2 - s1 - 1);
          if (!tex.empty()) k.vt = ResolveIndex(r, tex, t[i].column, vt.size(), "texture");
          if (s2 != std::string_view::npos) {
            k.vn = ResolveIndex(r, s.substr(s2 + 1), t[i].column, vn.size(), "normal");
          }
        }
        auto [it, added] = b.index.emplace(k, static_cast<uint32_t>(b.mesh.positions.size()));
        if (added) {
          b.mesh.positions.push_back(v[k.v]);
          b.mesh.normals.push_back(k.vn >= 0 ? Normalize(vn[k.vn]) : Vec3(0));
          b.mesh.uvs.push_back(k.vt >= 0 ? vt[k.vt] : Vec2{});
          b.all_normals &= k.vn >= 0 && IsFinite(b.mesh.normals.back());
          b.any_uvs |= k.vt >= 0;
        }
        face.push_back(it->second);
      }
      // Fan triangulation of convex polygons.
      for (size_t i = 1; i + 1 < face.size(); ++i) {
        b.mesh.indices.insert(b.mesh.indices.end(), {face[0], face[i], face[i + 1]});
      }
    } else if (key == "o" || key == "g" || key == "s" || key == "l" || key == "p") {
      // Groups, smoothing groups, lines and points do not change the triangles we draw.
    } else {
      out.warnings.push_back(r.Where(t[0].column) + ": ignored '" + std::string(key) + "'");
    }
  }
  for (MeshBuilder& b : builders) {
    if (b.mesh.indices.empty()) continue;
    if (!b.all_normals) b.mesh.normals.clear();
    if (!b.any_uvs) b.mesh.uvs.clear();
    out.meshes.push_back(std::move(b.mesh));
  }
  if (out.meshes.empty()) throw Error(SourceLocation{path}, "no faces in the OBJ file");
  return out;
}

std::vector<int> AddToScene(const ObjScene& obj, Scene* scene) {
  std::vector<int> material_ids;
  for (const MaterialParams& p : obj.materials)
    material_ids.push_back(scene->AddMaterial(Material(p)));
  std::vector<int> meshes;
  for (TriangleMesh m : obj.meshes) {
    m.material = material_ids[m.material];
    meshes.push_back(scene->AddMesh(std::move(m)));
  }
  return meshes;
}

}  // namespace ph::raytrace
