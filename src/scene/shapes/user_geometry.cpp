#include "scene/shapes/user_geometry.h"

namespace ears {

namespace {

void boundsCallback(const RTCBoundsFunctionArguments* args) {
    const auto* shape = static_cast<const AnalyticGeometry*>(args->geometryUserPtr);
    const Bounds3 b = shape->analyticBounds();
    RTCBounds* out = args->bounds_o;
    out->lower_x = b.lo.x;
    out->lower_y = b.lo.y;
    out->lower_z = b.lo.z;
    out->upper_x = b.hi.x;
    out->upper_y = b.hi.y;
    out->upper_z = b.hi.z;
}

void intersectCallback(const RTCIntersectFunctionNArguments* args) {
    if (args->N != 1 || !args->valid[0]) return;
    const auto* shape = static_cast<const AnalyticGeometry*>(args->geometryUserPtr);
    auto* rayhit = reinterpret_cast<RTCRayHit*>(args->rayhit);
    RTCRay& ray = rayhit->ray;
    const Vec3 o(ray.org_x, ray.org_y, ray.org_z);
    const Vec3 d(ray.dir_x, ray.dir_y, ray.dir_z);
    const float t = shape->intersectDistance(o, d, ray.tnear, ray.tfar);
    if (t < 0) return;
    ray.tfar = t;
    RTCHit& hit = rayhit->hit;
    hit.u = 0;
    hit.v = 0;
    hit.Ng_x = 0;
    hit.Ng_y = 0;
    hit.Ng_z = 1;
    hit.primID = args->primID;
    hit.geomID = args->geomID;
    hit.instID[0] = args->context->instID[0];
}

void occludedCallback(const RTCOccludedFunctionNArguments* args) {
    if (args->N != 1 || !args->valid[0]) return;
    const auto* shape = static_cast<const AnalyticGeometry*>(args->geometryUserPtr);
    auto* ray = reinterpret_cast<RTCRay*>(args->ray);
    const Vec3 o(ray->org_x, ray->org_y, ray->org_z);
    const Vec3 d(ray->dir_x, ray->dir_y, ray->dir_z);
    if (shape->intersectDistance(o, d, ray->tnear, ray->tfar) >= 0) ray->tfar = -kInfinity;
}

}  // namespace

unsigned attachUserGeometry(RTCDevice device, RTCScene scene, const AnalyticGeometry* shape) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geom, 1);
    rtcSetGeometryUserData(geom, const_cast<AnalyticGeometry*>(shape));
    rtcSetGeometryBoundsFunction(geom, boundsCallback, nullptr);
    rtcSetGeometryIntersectFunction(geom, intersectCallback);
    rtcSetGeometryOccludedFunction(geom, occludedCallback);
    rtcCommitGeometry(geom);
    const unsigned id = rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    return id;
}

}  // namespace ears
