// The one file that includes Embree: device set-up, error callback, BVH building, ray queries.
#include "raytrace/embree_device.h"

#include <embree3/rtcore.h>

#include <cstring>
#include <mutex>

#include "core/check.h"
#include "core/error.h"

namespace ph::raytrace {

struct DeviceErrorState {
  std::mutex mutex;
  std::string message;
};

namespace {

const char* ErrorName(RTCError code) {
  switch (code) {
    case RTC_ERROR_UNKNOWN:
      return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
    default:
      return "no error";
  }
}

// Embree calls this from whichever thread hit the error; we keep the message and throw it
// from the calling API function (throwing through Embree's C frames is not allowed).
void OnError(void* user, RTCError code, const char* str) {
  auto* state = static_cast<DeviceErrorState*>(user);
  std::lock_guard<std::mutex> lock(state->mutex);
  if (state->message.empty()) {
    state->message = std::string("Embree: ") + ErrorName(code) + ": " + (str ? str : "");
  }
}

RTCBuildQuality ToEmbree(BuildQuality q) {
  switch (q) {
    case BuildQuality::kLow:
      return RTC_BUILD_QUALITY_LOW;
    case BuildQuality::kHigh:
      return RTC_BUILD_QUALITY_HIGH;
    case BuildQuality::kRefit:
      return RTC_BUILD_QUALITY_REFIT;
    default:
      return RTC_BUILD_QUALITY_MEDIUM;
  }
}

RTCScene Scene(void* p) {
  return static_cast<RTCScene>(p);
}
RTCGeometry Geometry(void* p) {
  return static_cast<RTCGeometry>(p);
}

void ToEmbree(const RawRay& r, RTCRay* out) {
  out->org_x = r.org.x;
  out->org_y = r.org.y;
  out->org_z = r.org.z;
  out->dir_x = r.dir.x;
  out->dir_y = r.dir.y;
  out->dir_z = r.dir.z;
  out->tnear = r.tnear;
  out->tfar = r.tfar;
  out->time = r.time;
  out->mask = 0xFFFFFFFFu;
  out->id = 0;
  out->flags = 0;
}

void SetTransform(RTCGeometry g, const Transform& x) {
  // Embree wants the 3×4 row-major matrix as RTC_FORMAT_FLOAT3X4_ROW_MAJOR.
  rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, &x.m[0][0]);
}

}  // namespace

EmbreeDevice::EmbreeDevice(const DeviceOptions& options)
    : errors_(std::make_unique<DeviceErrorState>()) {
  std::string config = "threads=" + std::to_string(options.build_threads);
  if (!options.max_isa.empty()) config += ",max_isa=" + options.max_isa;
  RTCDevice device = rtcNewDevice(config.c_str());
  if (!device) {
    throw Error("Embree: cannot create a device with \"" + config +
                "\": " + ErrorName(rtcGetDeviceError(nullptr)));
  }
  rtcSetDeviceErrorFunction(device, OnError, errors_.get());
  device_ = device;
}

EmbreeDevice::~EmbreeDevice() {
  rtcReleaseDevice(static_cast<RTCDevice>(device_));
}

void EmbreeDevice::ThrowPendingError() const {
  std::string message;
  {
    std::lock_guard<std::mutex> lock(errors_->mutex);
    message.swap(errors_->message);
  }
  if (!message.empty()) throw Error(message);
}

EmbreeScene::EmbreeScene(const EmbreeDevice& device, bool dynamic) : device_(device) {
  RTCScene scene = rtcNewScene(static_cast<RTCDevice>(device.handle()));
  device_.ThrowPendingError();
  if (dynamic) rtcSetSceneFlags(scene, RTC_SCENE_FLAG_DYNAMIC);
  rtcSetSceneBuildQuality(scene, dynamic ? RTC_BUILD_QUALITY_LOW : RTC_BUILD_QUALITY_MEDIUM);
  scene_ = scene;
}

EmbreeScene::~EmbreeScene() {
  for (void* g : geometries_)
    rtcReleaseGeometry(Geometry(g));
  rtcReleaseScene(Scene(scene_));
}

uint32_t EmbreeScene::AddTriangles(const std::vector<Vec3>& positions,
                                   const std::vector<uint32_t>& indices, BuildQuality quality) {
  PH_CHECK(indices.size() % 3 == 0);
  RTCGeometry g =
      rtcNewGeometry(static_cast<RTCDevice>(device_.handle()), RTC_GEOMETRY_TYPE_TRIANGLE);
  // rtcSetNewGeometryBuffer pads the buffer so Embree's 16-byte loads stay in bounds.
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), positions.size()));
  auto* i = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), indices.size() / 3));
  device_.ThrowPendingError();
  std::memcpy(v, positions.data(), positions.size() * sizeof(Vec3));
  std::memcpy(i, indices.data(), indices.size() * sizeof(uint32_t));
  rtcSetGeometryBuildQuality(g, ToEmbree(quality));
  rtcCommitGeometry(g);
  const uint32_t id = rtcAttachGeometry(Scene(scene_), g);
  device_.ThrowPendingError();
  PH_CHECK(id == geometries_.size());
  geometries_.push_back(g);
  return id;
}

void EmbreeScene::UpdateVertices(uint32_t geometry, const std::vector<Vec3>& positions) {
  PH_CHECK(geometry < geometries_.size());
  RTCGeometry g = Geometry(geometries_[geometry]);
  if (rtcGetGeometryUserData(g) != nullptr) {
    // It was motion-blurred: back to one step, in a fresh buffer.
    UpdateVertices(geometry, std::vector<std::vector<Vec3>>{positions});
    return;
  }
  auto* v = static_cast<float*>(rtcGetGeometryBufferData(g, RTC_BUFFER_TYPE_VERTEX, 0));
  std::memcpy(v, positions.data(), positions.size() * sizeof(Vec3));
  rtcUpdateGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0);
  rtcCommitGeometry(g);
  device_.ThrowPendingError();
}

void EmbreeScene::UpdateVertices(uint32_t geometry, const std::vector<std::vector<Vec3>>& steps) {
  PH_CHECK(geometry < geometries_.size());
  PH_CHECK(!steps.empty() && steps.size() <= RTC_MAX_TIME_STEP_COUNT);
  RTCGeometry g = Geometry(geometries_[geometry]);
  const auto n = static_cast<unsigned>(steps.size());
  rtcSetGeometryTimeStepCount(g, n);
  for (unsigned t = 0; t < n; ++t) {
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, t, RTC_FORMAT_FLOAT3, 3 * sizeof(float), steps[t].size()));
    device_.ThrowPendingError();
    std::memcpy(v, steps[t].data(), steps[t].size() * sizeof(Vec3));
  }
  // The user-data pointer marks a geometry with more than one step (it is never read).
  rtcSetGeometryUserData(g, n > 1 ? g : nullptr);
  rtcCommitGeometry(g);
  device_.ThrowPendingError();
}

void EmbreeScene::SetInstanceTransform(uint32_t geometry, const std::vector<Transform>& steps) {
  PH_CHECK(geometry < geometries_.size());
  PH_CHECK(!steps.empty() && steps.size() <= RTC_MAX_TIME_STEP_COUNT);
  RTCGeometry g = Geometry(geometries_[geometry]);
  rtcSetGeometryTimeStepCount(g, static_cast<unsigned>(steps.size()));
  for (size_t t = 0; t < steps.size(); ++t) {
    rtcSetGeometryTransform(g, static_cast<unsigned>(t), RTC_FORMAT_FLOAT3X4_ROW_MAJOR,
                            &steps[t].m[0][0]);
  }
  rtcCommitGeometry(g);
  device_.ThrowPendingError();
}

uint32_t EmbreeScene::AddInstance(const EmbreeScene& child, const Transform& X_this_child) {
  RTCGeometry g =
      rtcNewGeometry(static_cast<RTCDevice>(device_.handle()), RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(g, Scene(child.scene_));
  SetTransform(g, X_this_child);
  rtcCommitGeometry(g);
  const uint32_t id = rtcAttachGeometry(Scene(scene_), g);
  device_.ThrowPendingError();
  PH_CHECK(id == geometries_.size());
  geometries_.push_back(g);
  return id;
}

void EmbreeScene::SetInstanceTransform(uint32_t geometry, const Transform& X_this_child) {
  PH_CHECK(geometry < geometries_.size());
  RTCGeometry g = Geometry(geometries_[geometry]);
  rtcSetGeometryTimeStepCount(g, 1);
  SetTransform(g, X_this_child);
  rtcCommitGeometry(g);
  device_.ThrowPendingError();
}

void EmbreeScene::SetDynamic() {
  rtcSetSceneFlags(Scene(scene_), RTC_SCENE_FLAG_DYNAMIC);
  rtcSetSceneBuildQuality(Scene(scene_), RTC_BUILD_QUALITY_LOW);
  device_.ThrowPendingError();
}

void EmbreeScene::Commit() {
  rtcCommitScene(Scene(scene_));
  device_.ThrowPendingError();
}

bool EmbreeScene::Intersect(const RawRay& ray, RawHit* hit) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  ToEmbree(ray, &rh.ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(Scene(scene_), &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  hit->t = rh.ray.tfar;
  hit->u = rh.hit.u;
  hit->v = rh.hit.v;
  hit->ng = {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z};
  hit->geometry = rh.hit.geomID;
  hit->primitive = rh.hit.primID;
  hit->instance =
      rh.hit.instID[0] == RTC_INVALID_GEOMETRY_ID ? RawHit::kNoInstance : rh.hit.instID[0];
  return true;
}

bool EmbreeScene::Occluded(const RawRay& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r;
  ToEmbree(ray, &r);
  rtcOccluded1(Scene(scene_), &context, &r);
  // Embree sets tfar to -inf when the ray is blocked.
  return r.tfar < 0;
}

size_t EmbreeScene::IntersectRaw(const std::vector<RawRay>& rays) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  size_t hits = 0;
  for (const RawRay& ray : rays) {
    RTCRayHit rh;
    ToEmbree(ray, &rh.ray);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(Scene(scene_), &context, &rh);
    hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  }
  return hits;
}

}  // namespace ph::raytrace
