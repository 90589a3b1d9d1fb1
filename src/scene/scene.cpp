#include "scene/scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "core/log.h"
#include "media/heterogeneous_medium.h"
#include "media/medium.h"
#include "scene/interaction.h"
#include "scene/medium_closure.h"

namespace ears {

namespace {
// Optical depth a boundary crossing may skip before the load warns (a 5 % darkening of
// what passes straight through).
constexpr double kMaxSkippedOpticalDepth = 0.05;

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
        shape->prepare();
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
    mediaBounds_ = computeMediaBounds(withCamera);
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

    warnAboutOverlappingMedia();
    warnAboutOpenMediumBoundaries();
    findSurfaceFreeBoxes();

    hasNullSurfaces_ = false;
    surfacesBlockShadowRays_ = true;
    for (const ShapeRef& shape : shapes) {
        if (!shape->bsdf) continue;
        if (shape->bsdf->isNull()) hasNullSurfaces_ = true;
        if (shape->bsdf->lobes() & kLobeNull) surfacesBlockShadowRays_ = false;
    }
}

void Scene::warnAboutOverlappingMedia() const {
    // Media are switched by the last boundary crossed (Mitsuba's rule). That is exact for
    // disjoint and nested media, but two interiors that partly overlap are resolved by
    // crossing order, not by any mixing: say so instead of rendering it silently.
    auto boxesOverlap = [](const Bounds3& a, const Bounds3& b) {
        return a.lo.x < b.hi.x && b.lo.x < a.hi.x && a.lo.y < b.hi.y && b.lo.y < a.hi.y &&
               a.lo.z < b.hi.z && b.lo.z < a.hi.z;
    };
    auto contains = [](const Bounds3& outer, const Bounds3& inner) {
        return outer.contains(inner.lo) && outer.contains(inner.hi);
    };
    std::vector<const Shape*> withInterior;
    for (const ShapeRef& s : shapes)
        if (s->interior) withInterior.push_back(s.get());
    for (size_t i = 0; i < withInterior.size(); ++i)
        for (size_t j = i + 1; j < withInterior.size(); ++j) {
            const Shape& a = *withInterior[i];
            const Shape& b = *withInterior[j];
            if (a.interior == b.interior) continue;  // one medium split into pieces
            const Bounds3 ba = a.bounds(), bb = b.bounds();
            if (!boxesOverlap(ba, bb) || contains(ba, bb) || contains(bb, ba)) continue;
            // A nested shape declares the outer medium as its exterior.
            if (a.exterior == b.interior || b.exterior == a.interior) continue;
            logWarning(formatLocation(sourceFile, 0,
                                      "shapes '" + a.name + "' and '" + b.name +
                                          "' have different interior media and their bounds "
                                          "overlap; where the interiors overlap, the medium is "
                                          "the one of the boundary crossed last"));
        }
}

void Scene::warnAboutOpenMediumBoundaries() const {
    for (const auto& medium : media) {
        const Medium* m = medium.get();
        // The camera's medium fills the region around the camera, which need not be closed
        // (a room open to the sky). Any other medium is entered only through its boundary:
        // every surface with the medium on exactly one side (a fog box, and the objects in
        // it that give the fog as their exterior). A surface with it on both sides is no
        // boundary; one with it on neither is none of its business.
        if (m == cameraMedium) continue;
        std::vector<const Shape*> boundary;
        bool anyInterior = false;
        for (const ShapeRef& s : shapes) {
            anyInterior = anyInterior || s->interior == m;
            if ((s->interior == m) != (s->exterior == m)) boundary.push_back(s.get());
        }
        // A medium no surface has inside it is outside them all: unbounded.
        if (!anyInterior || boundary.empty()) continue;
        const MediumClosure closure = findMediumClosure(boundary);
        if (!closure.checked) {
            logInfo(formatLocation(sourceFile, 0,
                                   "the boundary of the medium inside '" + boundary[0]->name +
                                       "' has too many triangles to check that it closes"));
            continue;
        }
        if (closure.openEdges == 0 && closure.openShapes == 0) continue;
        std::string names = "'" + boundary[0]->name + "'";
        if (boundary.size() > 1) names += " and " + std::to_string(boundary.size() - 1) + " more";
        std::string what;
        if (closure.openEdges > 0) {
            char where[160];
            std::snprintf(where, sizeof where, "%zu open edge%s, one at (%g, %g, %g)",
                          closure.openEdges, closure.openEdges == 1 ? "" : "s",
                          double(closure.openEdgeExample.x), double(closure.openEdgeExample.y),
                          double(closure.openEdgeExample.z));
            what = where;
        }
        if (closure.openShapes > 0)
            what += (what.empty() ? "" : "; ") + std::to_string(closure.openShapes) +
                    (closure.openShapes == 1 ? " disk" : " disks") +
                    ", whose rims this check does not match against other surfaces";
        logWarning(formatLocation(
            sourceFile, 0,
            "the surfaces that bound a medium (" + names +
                ", with it on one side) do not close around it (" + what +
                "): a ray that passes an open edge enters or leaves the medium without "
                "crossing its boundary, so the medium leaks; close the surface"));
    }
}

void Scene::useSurfaceFreeBoxes(bool use) {
    if (use)
        findSurfaceFreeBoxes();
    else
        surfaceFreeBoxes_.clear();
}

void Scene::findSurfaceFreeBoxes() {
    surfaceFreeBoxes_.clear();
    // A box no surface enters but for pieces lying in its face planes. A boundary drawn on
    // the box's faces may sit an ulp off them: a tenth of the offset every spawned ray
    // takes from a surface (rayOffsetScale) is well inside the renderer's geometric
    // tolerance.
    const auto planeTolerance = [](const Bounds3& box) {
        const float extent = std::max({std::abs(box.lo.x), std::abs(box.lo.y), std::abs(box.lo.z),
                                       std::abs(box.hi.x), std::abs(box.hi.y), std::abs(box.hi.z)});
        return 0.1f * rayOffsetScale(Vec3(extent));
    };
    const auto isFree = [&](const Bounds3& box) {
        const float tolerance = planeTolerance(box);
        return std::none_of(shapes.begin(), shapes.end(), [&](const ShapeRef& shape) {
            return shape->mayEnterBox(box, tolerance);
        });
    };
    for (const auto& medium : media) {
        const Medium* m = medium.get();
        Bounds3 box = m->bounds();
        bool finite = box.valid();
        for (int a = 0; a < 3; ++a)
            finite = finite && std::isfinite(box.lo[a]) && std::isfinite(box.hi[a]);
        if (!finite) continue;  // homogeneous media fill their boundaries: no box
        // A medium only inside its boundaries (not the camera's, no shape's exterior) lies
        // within the boundaries' bounds.
        bool bounded = m != cameraMedium;
        Bounds3 boundaries;
        for (const ShapeRef& shape : shapes) {
            if (shape->exterior == m) bounded = false;
            if (shape->interior == m) boundaries.expand(shape->bounds());
        }
        bounded = bounded && boundaries.valid();
        // Boundaries on the faces of their bounds leave those bounds free: the box is the
        // bounds, where the grid is zero outside its own (walks cross that part at no
        // cost), and a walk that leaves the box may cross the boundary right there.
        if (bounded && isFree(boundaries)) {
            SurfaceFreeBox free{m, boundaries};
            free.exitCrossesBoundary =
                boundaryIsBox(m, boundaries, planeTolerance(boundaries), &free.outside);
            free.onlyPassThrough =
                free.exitCrossesBoundary &&
                std::none_of(shapes.begin(), shapes.end(), [&](const ShapeRef& shape) {
                    return (shape->bsdf->lobes() & kLobeNull) && shape->interior != m;
                });
            surfaceFreeBoxes_.push_back(free);
            continue;
        }
        // Otherwise the grid's box, clipped to the boundaries' bounds.
        if (bounded) {
            box.lo = maxVec(box.lo, boundaries.lo);
            box.hi = minVec(box.hi, boundaries.hi);
            if (!box.valid()) continue;
        }
        if (isFree(box)) surfaceFreeBoxes_.push_back(SurfaceFreeBox{m, box});
    }
}

bool Scene::boundaryIsBox(const Medium* medium, const Bounds3& box, float tolerance,
                          const Medium** outside) const {
    // Any other surface within a few spawn offsets of the box could be met where a ray
    // leaves it, before the boundary or in its place.
    const float margin = 20 * tolerance;
    Bounds3 near = box;
    near.lo = near.lo - Vec3(margin);
    near.hi = near.hi + Vec3(margin);
    std::array<double, 6> areaOnFace{};
    bool first = true;
    for (const ShapeRef& shape : shapes) {
        if (shape->interior != medium) {
            if (shape->mayEnterBox(near, 0.0f)) return false;
            continue;
        }
        if (!shape->bsdf->isNull() || shape->emitter) return false;
        if (!first && shape->exterior != *outside) return false;
        *outside = shape->exterior;
        first = false;
        if (!shape->addAreaOnBoxFaces(box, tolerance, areaOnFace)) return false;
    }
    // Every face covered: pieces that all lie on the faces and add up to the faces' areas
    // leave no hole (short of overlaps that cancel holes exactly).
    const Vec3 e = box.extent();
    for (int axis = 0; axis < 3; ++axis) {
        const double faceArea = double(e[(axis + 1) % 3]) * double(e[(axis + 2) % 3]);
        for (int side = 0; side < 2; ++side)
            if (!(std::abs(areaOnFace[size_t(2 * axis + side)] - faceArea) <= 1e-4 * faceArea))
                return false;
    }
    return !first;
}

namespace {
// A ray that crosses a medium's boundary starts again rayOffsetScale past it, so each
// crossing skips that much of the medium. Where the medium is so dense that the skipped
// layer has a noticeable optical depth, the medium renders darker than it is, whatever
// its albedo: said once, at load.
void warnIfBoundaryOffsetSkipsMedium(const Medium& m, const Bounds3& region) {
    float sigmaMax = 0;
    if (m.kind() == MediumKind::Homogeneous) {
        sigmaMax = m.at(region.center()).sigmaT().maxValue();
    } else {
        const auto& desc = static_cast<const HeterogeneousMedium&>(m).desc();
        sigmaMax = desc.density.maxValue().maxValue() * desc.scale;
    }
    const float reach =
        std::max({std::fabs(region.lo.x), std::fabs(region.lo.y), std::fabs(region.lo.z),
                  std::fabs(region.hi.x), std::fabs(region.hi.y), std::fabs(region.hi.z)});
    const double skipped = double(sigmaMax) * double(rayOffsetScale(Vec3(reach)));
    if (!(skipped > kMaxSkippedOpticalDepth)) return;
    char message[320];
    std::snprintf(message, sizeof message,
                  "a %s medium with an extinction of up to %g: each ray entering it starts "
                  "%g past its boundary, an optical depth of %.2g skipped, so it renders "
                  "darker than it is (scale the scene or lower the extinction so that the "
                  "mean free path is well above %g)",
                  m.typeName().c_str(), double(sigmaMax), double(rayOffsetScale(Vec3(reach))),
                  skipped, double(rayOffsetScale(Vec3(reach))) / kMaxSkippedOpticalDepth);
    logWarning(message);
}
}  // namespace

Bounds3 Scene::computeMediaBounds(const Bounds3& withCamera) const {
    Bounds3 all;
    for (const auto& medium : media) {
        const Medium* m = medium.get();
        Bounds3 region;
        bool unbounded = m == cameraMedium;
        for (const ShapeRef& shape : shapes) {
            if (shape->exterior == m) unbounded = true;
            if (shape->interior == m) region.expand(shape->bounds());
        }
        if (unbounded) region = withCamera;
        if (!region.valid()) continue;  // declared but never entered
        if (!unbounded) warnIfBoundaryOffsetSkipsMedium(*m, region);
        // A grid medium is zero outside its own bounds.
        const Bounds3 own = m->bounds();
        region.lo = maxVec(region.lo, own.lo);
        region.hi = minVec(region.hi, own.hi);
        if (region.valid()) all.expand(region);
    }
    return all;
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
