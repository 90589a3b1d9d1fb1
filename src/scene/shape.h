// Shape interface: geometry registered with Embree, surface queries for hits, and
// sampling for area lights. Triangle meshes (obj, ply, serialized, rectangle, cube) and
// analytic spheres and disks (Embree user geometry).
#pragma once

#include <embree3/rtcore.h>

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "core/transform.h"
#include "core/vec.h"
#include "scene/bsdf.h"
#include "scene/emitter.h"
#include "scene/interaction.h"
#include "scene/mesh_data.h"

namespace ears {

class Medium;

struct ShapeSample {
    Vec3 p;  // sampled point
    Vec3 n;  // surface normal there (outward)
    Vec2 uv;
    float pdf = 0;  // solid-angle density as seen from the reference point
};

class Shape {
public:
    virtual ~Shape() = default;

    // Registers the geometry in `scene` and returns its Embree geometry id.
    virtual unsigned addToEmbree(RTCDevice device, RTCScene scene) const = 0;
    // Fills the interaction for a hit found by Embree.
    virtual void fillInteraction(const Ray& ray, float t, unsigned primId, float u, float v,
                                 SurfaceInteraction& si) const = 0;
    virtual Bounds3 bounds() const = 0;
    // Whether the surface may have a point inside `box` (closed) that does not lie in one of
    // the box's face planes, within `planeTolerance`: what Scene::build asks to find boxes
    // that rays cross without meeting a surface. Conservative: true when the shape cannot
    // tell, as this default does wherever the bounds touch the box.
    virtual bool mayEnterBox(const Bounds3& box, float planeTolerance) const;
    // If the whole surface lies on the box's faces (within `tolerance`) with its normals
    // pointing out of the box, adds its area on each face to `areaOnFace` (indexed as
    // boxFaceHoldingTriangle) and returns true; false otherwise, or when the shape cannot
    // tell, as this default. What Scene::build asks to find media bounded by their box.
    virtual bool addAreaOnBoxFaces(const Bounds3& box, float tolerance,
                                   std::array<double, 6>& areaOnFace) const;
    // For the check that a medium's boundary closes (scene/medium_closure.h): an analytic
    // shape says whether it closes; a mesh answers Triangles and gives its world-space
    // mesh. A shape that cannot tell, as this default, claims to close (no warning).
    enum class Closure { Closed, Open, Triangles };
    virtual Closure closure() const { return Closure::Closed; }
    virtual const MeshData* worldMesh() const { return nullptr; }
    // Called once by Scene::build after the BSDF is bound (shapes may specialise on it).
    virtual void prepare() {}
    virtual float surfaceArea() const = 0;

    // Samples a point on the shape as seen from `ref` (density in solid angle).
    virtual std::optional<ShapeSample> sampleFrom(const Vec3& ref, Vec2 u) const = 0;
    // Solid-angle density of sampleFrom(ref) producing the point `hit`.
    virtual float pdfFrom(const Vec3& ref, const SurfaceInteraction& hit) const = 0;

    std::string name;    // id or file name, for messages
    BsdfRef bsdf;        // never null after loading (defaults to a white diffuse)
    EmitterRef emitter;  // area light or null
    const Medium* interior = nullptr;
    const Medium* exterior = nullptr;
};

using ShapeRef = std::shared_ptr<Shape>;

}  // namespace ears
