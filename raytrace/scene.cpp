// Scene assembly, Embree BVH building and refitting, and turning hits into surface data.
#include "raytrace/scene.h"

#include <algorithm>
#include <bit>
#include <cstring>

#include "core/check.h"
#include "core/error.h"

namespace ph::raytrace {

namespace {

// Time step k and the fraction f of the way to step k + 1 at `time` in [0, 1] for n steps.
struct StepLerp {
  size_t k;
  float f;
};
StepLerp StepAt(float time, size_t n) {
  const float s = std::clamp(time, 0.0f, 1.0f) * static_cast<float>(n - 1);
  const size_t k = std::min(static_cast<size_t>(s), n - 2);
  return {k, s - static_cast<float>(k)};
}

// A motion-blurred instance's X_WM at `time`, its steps interpolated element by element.
Transform TransformAt(const std::vector<Transform>& steps, float time) {
  const StepLerp s = StepAt(time, steps.size());
  Transform X_WM;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      X_WM.m[r][c] = (1 - s.f) * steps[s.k].m[r][c] + s.f * steps[s.k + 1].m[r][c];
    }
  }
  return X_WM;
}

}  // namespace

Scene::Scene(const DeviceOptions& device)
    : device_(std::make_unique<EmbreeDevice>(device)),
      top_(std::make_unique<EmbreeScene>(*device_, false)) {}

Scene::~Scene() {
  // BVHs before the device that owns them.
  top_.reset();
  for (auto& m : meshes_)
    m.own.reset();
}

int Scene::AddMaterial(const Material& m) {
  materials_.push_back(m);
  return static_cast<int>(materials_.size()) - 1;
}

void Scene::Validate(const TriangleMesh& mesh) const {
  const size_t n = mesh.positions.size();
  if (mesh.indices.empty() || mesh.indices.size() % 3 != 0) {
    throw Error("mesh: needs a multiple of three indices, and at least one triangle");
  }
  if (!mesh.normals.empty() && mesh.normals.size() != n) throw Error("mesh: normal count");
  if (!mesh.uvs.empty() && mesh.uvs.size() != n) throw Error("mesh: uv count");
  if (!mesh.rest_positions.empty() && mesh.rest_positions.size() != n) {
    throw Error("mesh: rest position count");
  }
  for (const Vec3& p : mesh.rest_positions) {
    if (!IsFinite(p)) throw Error("mesh: non-finite rest position");
  }
  for (uint32_t i : mesh.indices) {
    if (i >= n) throw Error("mesh: index " + std::to_string(i) + " out of range");
  }
  for (const Vec3& p : mesh.positions) {
    if (!IsFinite(p)) throw Error("mesh: non-finite vertex position");
  }
  if (mesh.material < 0 || mesh.material >= static_cast<int>(materials_.size())) {
    throw Error("mesh: material " + std::to_string(mesh.material) + " does not exist");
  }
}

int Scene::AddMesh(TriangleMesh mesh) {
  Validate(mesh);
  MeshEntry e;
  const BuildQuality q = mesh.deformable ? BuildQuality::kRefit : BuildQuality::kMedium;
  if (mesh.deformable) top_->SetDynamic();
  e.geometry = top_->AddTriangles(mesh.positions, mesh.indices, q);
  e.mesh = std::move(mesh);
  meshes_.push_back(std::move(e));
  top_geometries_.push_back({false, static_cast<int>(meshes_.size()) - 1});
  PH_CHECK(top_geometries_.size() == meshes_.back().geometry + 1);
  return static_cast<int>(meshes_.size()) - 1;
}

int Scene::AddPrototype(TriangleMesh mesh) {
  Validate(mesh);
  MeshEntry e;
  e.prototype = true;
  e.own = std::make_unique<EmbreeScene>(*device_, mesh.deformable);
  e.geometry = e.own->AddTriangles(mesh.positions, mesh.indices,
                                   mesh.deformable ? BuildQuality::kRefit : BuildQuality::kHigh);
  e.own->Commit();
  e.mesh = std::move(mesh);
  meshes_.push_back(std::move(e));
  return static_cast<int>(meshes_.size()) - 1;
}

int Scene::AddInstance(int mesh, const Transform& X_WM, int material) {
  if (mesh < 0 || mesh >= static_cast<int>(meshes_.size()) || !meshes_[mesh].prototype) {
    throw Error("instance: mesh " + std::to_string(mesh) + " is not a prototype");
  }
  if (material >= static_cast<int>(materials_.size())) throw Error("instance: bad material");
  InstanceEntry e{mesh, material < 0 ? meshes_[mesh].mesh.material : material, X_WM,
                  X_WM.Inverse()};
  e.geometry = top_->AddInstance(*meshes_[mesh].own, X_WM);
  instances_.push_back(e);
  top_geometries_.push_back({true, static_cast<int>(instances_.size()) - 1});
  return static_cast<int>(instances_.size()) - 1;
}

void Scene::SetInstanceTransform(int instance, const Transform& X_WM) {
  PH_CHECK(instance >= 0 && instance < static_cast<int>(instances_.size()));
  InstanceEntry& e = instances_[instance];
  e.X_WM = X_WM;
  e.X_MW = X_WM.Inverse();
  e.X_WM_steps.clear();
  top_->SetInstanceTransform(e.geometry, X_WM);
}

void Scene::UpdateMesh(int mesh, std::vector<Vec3> positions, std::vector<Vec3> normals) {
  PH_CHECK(mesh >= 0 && mesh < static_cast<int>(meshes_.size()));
  MeshEntry& e = meshes_[mesh];
  if (!e.mesh.deformable) throw Error("mesh " + std::to_string(mesh) + " is not deformable");
  if (positions.size() != e.mesh.positions.size() ||
      (!normals.empty() && normals.size() != positions.size())) {
    throw Error("mesh update: the vertex count must stay the same");
  }
  e.mesh.positions = std::move(positions);
  if (!normals.empty()) e.mesh.normals = std::move(normals);
  e.steps.clear();
  e.normal_steps.clear();
  EmbreeScene& holder = e.prototype ? *e.own : *top_;
  holder.UpdateVertices(e.geometry, e.mesh.positions);
  if (e.prototype) e.own->Commit();
  // The vectors moved: point the hit table at the new ones.
  if (committed_) BuildHitTargets();
}

void Scene::UpdateMesh(int mesh, std::vector<std::vector<Vec3>> steps,
                       std::vector<std::vector<Vec3>> normal_steps) {
  PH_CHECK(mesh >= 0 && mesh < static_cast<int>(meshes_.size()));
  MeshEntry& e = meshes_[mesh];
  if (!e.mesh.deformable) throw Error("mesh " + std::to_string(mesh) + " is not deformable");
  if (steps.size() < 2 || steps.size() > 129 ||
      (!normal_steps.empty() && normal_steps.size() != steps.size())) {
    throw Error("mesh update: 2 to 129 time steps, and normals for all or none of them");
  }
  for (size_t t = 0; t < steps.size(); ++t) {
    if (steps[t].size() != e.mesh.positions.size() ||
        (!normal_steps.empty() && normal_steps[t].size() != e.mesh.positions.size())) {
      throw Error("mesh update: the vertex count must stay the same");
    }
    for (const Vec3& p : steps[t]) {
      if (!IsFinite(p)) throw Error("mesh update: non-finite vertex position");
    }
  }
  EmbreeScene& holder = e.prototype ? *e.own : *top_;
  holder.UpdateVertices(e.geometry, steps);
  if (e.prototype) e.own->Commit();
  // The middle step stands for the mesh where one position is needed (bounds, counts).
  e.mesh.positions = steps[steps.size() / 2];
  if (!normal_steps.empty()) e.mesh.normals = normal_steps[steps.size() / 2];
  e.steps = std::move(steps);
  e.normal_steps = std::move(normal_steps);
  if (committed_) BuildHitTargets();
}

void Scene::SetInstanceTransform(int instance, const std::vector<Transform>& X_WM_steps) {
  PH_CHECK(instance >= 0 && instance < static_cast<int>(instances_.size()));
  if (X_WM_steps.size() < 2 || X_WM_steps.size() > 129) {
    throw Error("instance motion: 2 to 129 time steps");
  }
  InstanceEntry& e = instances_[instance];
  e.X_WM = X_WM_steps[X_WM_steps.size() / 2];
  e.X_MW = e.X_WM.Inverse();
  e.X_WM_steps = X_WM_steps;
  top_->SetInstanceTransform(e.geometry, X_WM_steps);
}

void Scene::AddLight(std::unique_ptr<Light> light) {
  PH_CHECK(light != nullptr);
  // User lights come first; emissive-mesh lights are rebuilt after them at each Commit.
  lights_.insert(lights_.begin() + static_cast<long>(user_lights_), std::move(light));
  ++user_lights_;
}

void Scene::BuildMeshLights() {
  lights_.resize(user_lights_);
  mesh_light_.assign(meshes_.size(), -1);
  for (size_t i = 0; i < meshes_.size(); ++i) {
    const MeshEntry& e = meshes_[i];
    // Emissive prototypes would need one light per instance; world meshes cover the need.
    if (e.prototype || !materials_[e.mesh.material].IsEmissive()) continue;
    mesh_light_[i] = static_cast<int>(lights_.size());
    lights_.push_back(MakeMeshLight(e.mesh.positions, e.mesh.normals, e.mesh.indices,
                                    materials_[e.mesh.material].emission()));
  }
  infinite_.clear();
  analytic_.clear();
  for (size_t i = 0; i < lights_.size(); ++i) {
    if (lights_[i]->IsInfinite()) infinite_.push_back(lights_[i].get());
    if (lights_[i]->IsAnalytic()) analytic_.push_back(static_cast<int>(i));
  }
}

void Scene::BuildHitTargets() {
  for (MeshEntry& e : meshes_) {
    const TriangleMesh& m = e.mesh;
    if (m.deformable || !e.triangles.empty()) continue;
    e.triangles.resize(m.indices.size() / 3);
    for (size_t t = 0; t < e.triangles.size(); ++t) {
      HitTriangle& h = e.triangles[t];
      for (int k = 0; k < 3; ++k) {
        const uint32_t i = m.indices[3 * t + k];
        h.p[k] = m.positions[i];
        h.n[k] = m.normals.empty() ? Vec3(0) : m.normals[i];
        h.uv[k] = m.uvs.empty() ? Vec2{} : m.uvs[i];
      }
    }
  }
  hit_targets_.clear();
  hit_targets_.reserve(top_geometries_.size());
  for (const TopGeometry& top : top_geometries_) {
    const InstanceEntry* inst = top.instance ? &instances_[top.index] : nullptr;
    const int mesh_id = inst ? inst->mesh : top.index;
    const TriangleMesh& m = meshes_[mesh_id].mesh;
    hit_targets_.push_back(
        HitTarget{m.positions.data(), m.normals.empty() ? nullptr : m.normals.data(),
                  m.uvs.empty() ? nullptr : m.uvs.data(), m.indices.data(),
                  meshes_[mesh_id].triangles.empty() ? nullptr : meshes_[mesh_id].triangles.data(),
                  inst ? top.index : -1, inst ? inst->material : m.material,
                  inst ? -1 : mesh_light_[mesh_id]});
    if (!meshes_[mesh_id].steps.empty()) hit_targets_.back().motion = &meshes_[mesh_id];
    if (!m.rest_positions.empty()) hit_targets_.back().rest = m.rest_positions.data();
  }
}

void Scene::Commit() {
  top_->Commit();
  BuildMeshLights();
  BuildHitTargets();
  committed_ = true;
}

size_t Scene::TriangleCount() const {
  size_t n = 0;
  for (const auto& e : meshes_) {
    if (!e.prototype) n += e.mesh.indices.size() / 3;
  }
  for (const auto& i : instances_)
    n += meshes_[i.mesh].mesh.indices.size() / 3;
  return n;
}

std::optional<SurfaceHit> Scene::Intersect(const Ray& ray) const {
  PH_CHECK(committed_);
  RawHit raw;
  if (!top_->Intersect(RawRay{ray.o, ray.d, 0, ray.tmax, ray.time}, &raw)) return std::nullopt;
  const bool through_instance = raw.instance != RawHit::kNoInstance;
  const HitTarget& m = hit_targets_[through_instance ? raw.instance : raw.geometry];
  const InstanceEntry* inst = m.instance >= 0 ? &instances_[m.instance] : nullptr;
  const float b1 = raw.u, b2 = raw.v, b0 = 1 - b1 - b2;

  // The hit is assembled from locals in one aggregate at the end: a SurfaceHit declared first
  // and filled in is zeroed first (a `rep stos` of ~100 bytes, and one more for the optional).
  // Position from barycentrics in the mesh frame: more precise than o + t d.
  Vec3 p, ng, ns;
  Vec2 uv;
  if (m.triangles) {
    // The same arithmetic as below on the same numbers, read from the triangle's record.
    const HitTriangle& tri = m.triangles[raw.primitive];
    p = b0 * tri.p[0] + b1 * tri.p[1] + b2 * tri.p[2];
    ng = Cross(tri.p[1] - tri.p[0], tri.p[2] - tri.p[0]);
    ns = m.normals ? b0 * tri.n[0] + b1 * tri.n[1] + b2 * tri.n[2] : ng;
    if (m.uvs) {
      uv = {b0 * tri.uv[0].x + b1 * tri.uv[1].x + b2 * tri.uv[2].x,
            b0 * tri.uv[0].y + b1 * tri.uv[1].y + b2 * tri.uv[2].y};
    } else {
      uv = {b1, b2};
    }
  } else {
    const uint32_t* tri = m.indices + 3 * static_cast<size_t>(raw.primitive);
    const uint32_t i0 = tri[0], i1 = tri[1], i2 = tri[2];
    if (!m.motion) {
      p = b0 * m.positions[i0] + b1 * m.positions[i1] + b2 * m.positions[i2];
      ng = Cross(m.positions[i1] - m.positions[i0], m.positions[i2] - m.positions[i0]);
      ns = ng;
      if (m.normals) ns = b0 * m.normals[i0] + b1 * m.normals[i1] + b2 * m.normals[i2];
    } else {
      // The triangle as it is at the ray's time, interpolated as Embree does.
      const StepLerp s = StepAt(ray.time, m.motion->steps.size());
      auto at = [&](const std::vector<std::vector<Vec3>>& v, uint32_t i) {
        return (1 - s.f) * v[s.k][i] + s.f * v[s.k + 1][i];
      };
      const Vec3 v0 = at(m.motion->steps, i0), v1 = at(m.motion->steps, i1),
                 v2 = at(m.motion->steps, i2);
      p = b0 * v0 + b1 * v1 + b2 * v2;
      ng = Cross(v1 - v0, v2 - v0);
      ns = ng;
      if (!m.motion->normal_steps.empty()) {
        const auto& n = m.motion->normal_steps;
        ns = b0 * at(n, i0) + b1 * at(n, i1) + b2 * at(n, i2);
      } else if (m.normals) {
        ns = b0 * m.normals[i0] + b1 * m.normals[i1] + b2 * m.normals[i2];
      }
    }
    if (m.uvs) {
      uv = {b0 * m.uvs[i0].x + b1 * m.uvs[i1].x + b2 * m.uvs[i2].x,
            b0 * m.uvs[i0].y + b1 * m.uvs[i1].y + b2 * m.uvs[i2].y};
    } else {
      uv = {b1, b2};
    }
  }
  if (inst && !inst->X_WM_steps.empty()) {
    const Transform X_WM = TransformAt(inst->X_WM_steps, ray.time);
    const Transform X_MW = X_WM.Inverse();
    p = X_WM.Point(p);
    ng = X_MW.TransposedVector(ng);
    ns = X_MW.TransposedVector(ns);
  } else if (inst) {
    p = inst->X_WM.Point(p);
    ng = inst->X_MW.TransposedVector(ng);
    ns = inst->X_MW.TransposedVector(ns);
  }
  Vec3 p_rest;
  if (m.rest) {
    // The rest position for textures and bump mapping, read only for meshes that have one.
    const uint32_t* tri = m.indices + 3 * static_cast<size_t>(raw.primitive);
    const Vec3 &r0 = m.rest[tri[0]], &r1 = m.rest[tri[1]], &r2 = m.rest[tri[2]];
    p_rest = b0 * r0 + b1 * r1 + b2 * r2;
  }
  // Embree does not report degenerate triangles, but guard the normal all the same.
  Vec3 ng_unit = LengthSquared(ng) > 0 ? Normalize(ng) : Vec3(0, 1, 0);
  const Vec3 ns_unit = LengthSquared(ns) > 0 ? Normalize(ns) : ng_unit;
  // The vertex normals say where the outside is; the geometric normal follows them.
  if (Dot(ng_unit, ns_unit) < 0) ng_unit = -ng_unit;
  return SurfaceHit{p,
                    ng_unit,
                    ns_unit,
                    uv,
                    raw.t,
                    m.material,
                    static_cast<int>(through_instance ? raw.instance : raw.geometry),
                    m.light,
                    ray.time,
                    raw.primitive,
                    b1,
                    b2,
                    m.rest != nullptr,
                    p_rest};
}

HitEdges Scene::Edges(const SurfaceHit& h) const {
  PH_CHECK(committed_ && h.has_rest);
  const HitTarget& m = hit_targets_[h.object];
  PH_CHECK(m.rest != nullptr);
  const InstanceEntry* inst = m.instance >= 0 ? &instances_[m.instance] : nullptr;
  const uint32_t* tri = m.indices + 3 * static_cast<size_t>(h.primitive);
  const uint32_t i0 = tri[0], i1 = tri[1], i2 = tri[2];
  HitEdges e;
  // The triangle as Intersect saw it: the same positions (a static mesh's records hold copies
  // of m.positions), at the ray's time for motion blur.
  if (!m.motion) {
    e.edge[0] = m.positions[i1] - m.positions[i0];
    e.edge[1] = m.positions[i2] - m.positions[i0];
  } else {
    const StepLerp s = StepAt(h.time, m.motion->steps.size());
    auto at = [&](uint32_t i) {
      return (1 - s.f) * m.motion->steps[s.k][i] + s.f * m.motion->steps[s.k + 1][i];
    };
    const Vec3 v0 = at(i0);
    e.edge[0] = at(i1) - v0;
    e.edge[1] = at(i2) - v0;
  }
  if (inst && !inst->X_WM_steps.empty()) {
    const Transform X_WM = TransformAt(inst->X_WM_steps, h.time);
    e.edge[0] = X_WM.Vector(e.edge[0]);
    e.edge[1] = X_WM.Vector(e.edge[1]);
  } else if (inst) {
    e.edge[0] = inst->X_WM.Vector(e.edge[0]);
    e.edge[1] = inst->X_WM.Vector(e.edge[1]);
  }
  e.rest_edge[0] = m.rest[i1] - m.rest[i0];
  e.rest_edge[1] = m.rest[i2] - m.rest[i0];
  return e;
}

bool Scene::Occluded(const Ray& ray) const {
  return top_->Occluded(RawRay{ray.o, ray.d, 0, ray.tmax, ray.time});
}

}  // namespace ph::raytrace
