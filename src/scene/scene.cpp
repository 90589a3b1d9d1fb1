#include "scene/scene.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/log.h"

namespace ears {

namespace {
void embreeErrorHandler(void*, RTCError code, const char* message) {
    logWarning(std::string("Embree error ") + std::to_string(int(code)) + ": " +
               (message ? message : ""));
}
}  // namespace

Scene::Scene() = default;

Scene::~Scene() {
    if (rtcScene_) rtcReleaseScene(rtcScene_);
    if (device_) rtcReleaseDevice(device_);
}

void Scene::build() {
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw std::runtime_error("cannot create Embree device");
    rtcSetDeviceErrorFunction(device_, embreeErrorHandler, nullptr);
    rtcScene_ = rtcNewScene(device_);
    // Robust traversal: no missed hits on edges shared by triangles (watertight meshes
    // stay watertight), worth its small cost for an unbiased renderer.
    rtcSetSceneFlags(rtcScene_, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(rtcScene_, RTC_BUILD_QUALITY_HIGH);

    bounds_ = Bounds3();
    for (const ShapeRef& shape : shapes) {
        const unsigned id = shape->addToEmbree(device_, rtcScene_);
        if (id >= shapeByGeomId_.size()) shapeByGeomId_.resize(id + 1, nullptr);
        shapeByGeomId_[id] = shape.get();
        bounds_.expand(shape->bounds());
        if (shape->emitter) shape->emitter->setShape(shape.get());
    }
    rtcCommitScene(rtcScene_);

    if (!bounds_.valid()) {
        bounds_.expand(Vec3(-1, -1, -1));
        bounds_.expand(Vec3(1, 1, 1));
    }
    camera_ = Camera(cameraDesc, film.width, film.height);
    camera_.medium = cameraMedium;
    // The bounding sphere of the geometry, grown to hold the camera, for infinite lights.
    Bounds3 withCamera = bounds_;
    withCamera.expand(camera_.position());
    const Vec3 center = withCamera.center();
    const float radius = std::fmax(1e-3f, 0.5f * length(withCamera.extent()));

    lights_.clear();
    infinite_.clear();
    for (const EmitterRef& emitter : emitters) {
        emitter->preprocess(center, radius);
        lights_.push_back(emitter.get());
        if (emitter->isInfinite()) infinite_.push_back(emitter.get());
    }
    // Uniform light selection, as Mitsuba does: power estimates of infinite lights are
    // not comparable with those of finite ones, and a bad guess costs more than it saves.
    lightPmf_.assign(lights_.size(), lights_.empty() ? 0.0f : 1.0f / float(lights_.size()));
    lightDistribution_ = Distribution1D(std::vector<float>(lights_.size(), 1.0f));

    hasNullSurfaces_ = false;
    for (const ShapeRef& shape : shapes)
        if (shape->bsdf && shape->bsdf->isNull()) hasNullSurfaces_ = true;
}

bool Scene::intersect(const Ray& ray, SurfaceInteraction& si) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh;
    rh.ray.org_x = ray.o.x;
    rh.ray.org_y = ray.o.y;
    rh.ray.org_z = ray.o.z;
    rh.ray.dir_x = ray.d.x;
    rh.ray.dir_y = ray.d.y;
    rh.ray.dir_z = ray.d.z;
    rh.ray.tnear = ray.tMin;
    rh.ray.tfar = ray.tMax;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.flags = 0;
    rh.ray.time = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(rtcScene_, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    const Shape* shape = shapeByGeomId_[rh.hit.geomID];
    shape->fillInteraction(ray, rh.ray.tfar, rh.hit.primID, rh.hit.u, rh.hit.v, si);
    return true;
}

bool Scene::occluded(const Ray& ray) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay r;
    r.org_x = ray.o.x;
    r.org_y = ray.o.y;
    r.org_z = ray.o.z;
    r.dir_x = ray.d.x;
    r.dir_y = ray.d.y;
    r.dir_z = ray.d.z;
    r.tnear = ray.tMin;
    r.tfar = ray.tMax;
    r.mask = 0xFFFFFFFFu;
    r.flags = 0;
    r.time = 0;
    rtcOccluded1(rtcScene_, &context, &r);
    return r.tfar < 0;
}

const Emitter* Scene::sampleEmitter(float u, float* pmf) const {
    if (lights_.empty()) return nullptr;
    const size_t i = lightDistribution_.sample(u);
    if (pmf) *pmf = lightPmf_[i];
    return lights_[i];
}

float Scene::emitterPmf(const Emitter* emitter) const {
    (void)emitter;
    return lights_.empty() ? 0.0f : 1.0f / float(lights_.size());
}

}  // namespace ears
