// Triangle meshes on Embree's built-in triangle geometry.
#include <cmath>
#include <stdexcept>

#include "core/distribution.h"
#include "core/triangle_box_overlap.h"
#include "core/warp.h"
#include "scene/shapes/shapes.h"

namespace ears {

namespace {

class TriangleMesh final : public Shape {
public:
    TriangleMesh(MeshData data, const Transform& toWorld, bool flipNormals, bool faceNormals)
        : mesh_(std::move(data)), flip_(flipNormals) {
        for (Vec3& p : mesh_.positions) p = toWorld.applyPoint(p);
        if (faceNormals || mesh_.normals.size() != mesh_.positions.size()) {
            mesh_.normals.clear();
        } else {
            for (Vec3& n : mesh_.normals) n = normalize(toWorld.applyNormal(n));
        }
        if (mesh_.uvs.size() != mesh_.positions.size()) mesh_.uvs.clear();
        std::vector<float> areas(mesh_.triangleCount());
        faceNormals_.resize(mesh_.triangleCount());
        for (size_t i = 0; i < areas.size(); ++i) {
            const Vec3& p0 = vertex(i, 0);
            const Vec3 c = cross(vertex(i, 1) - p0, vertex(i, 2) - p0);
            const float len = length(c);
            areas[i] = 0.5f * len;
            totalArea_ += areas[i];
            // Unit face normals are needed at every hit: computing them once saves a
            // cross product, a square root and a division per intersection.
            Vec3 n = len > 0 ? c / len : Vec3(0, 0, 1);
            faceNormals_[i] = flip_ ? -n : n;
        }
        areaDistribution_ = Distribution1D(std::move(areas));
        for (const Vec3& p : mesh_.positions) bounds_.expand(p);
    }

    unsigned addToEmbree(RTCDevice device, RTCScene scene) const override {
        RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                               RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                               mesh_.positions.size()));
        for (size_t i = 0; i < mesh_.positions.size(); ++i) {
            vb[3 * i + 0] = mesh_.positions[i].x;
            vb[3 * i + 1] = mesh_.positions[i].y;
            vb[3 * i + 2] = mesh_.positions[i].z;
        }
        auto* ib = static_cast<uint32_t*>(
            rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                    3 * sizeof(uint32_t), mesh_.triangleCount()));
        std::copy(mesh_.indices.begin(), mesh_.indices.end(), ib);
        rtcCommitGeometry(geom);
        const unsigned id = rtcAttachGeometry(scene, geom);
        rtcReleaseGeometry(geom);
        return id;
    }

    void fillInteraction(const Ray& ray, float t, unsigned primId, float u, float v,
                         SurfaceInteraction& si) const override {
        const Vec3& p0 = vertex(primId, 0);
        const Vec3& p1 = vertex(primId, 1);
        const Vec3& p2 = vertex(primId, 2);
        const float b0 = 1.0f - u - v;
        // Barycentric interpolation is more precise than o + t d far from the origin.
        si.p = p0 * b0 + p1 * u + p2 * v;
        si.t = t;
        const Vec3 ng = faceNormals_[primId];
        si.ng = ng;
        Vec3 ns = ng;
        if (!mesh_.normals.empty()) {
            const Vec3 interpolated = mesh_.normals[index(primId, 0)] * b0 +
                                      mesh_.normals[index(primId, 1)] * u +
                                      mesh_.normals[index(primId, 2)] * v;
            const float len = length(interpolated);
            if (len > 0 && std::isfinite(len))
                ns = flip_ ? -interpolated / len : interpolated / len;
        }
        if (!mesh_.uvs.empty()) {
            const Vec2 uv0 = mesh_.uvs[index(primId, 0)];
            const Vec2 uv1 = mesh_.uvs[index(primId, 1)];
            const Vec2 uv2 = mesh_.uvs[index(primId, 2)];
            si.uv = uv0 * b0 + uv1 * u + uv2 * v;
            // Isotropic BSDFs do not care about the tangent: skip the uv solve.
            si.shading =
                tangentFrame_ ? frameFromUv(ns, p0, p1, p2, uv0, uv1, uv2) : Frame::fromNormal(ns);
        } else if (!tangentFrame_) {
            si.uv = Vec2(u, v);
            si.shading = Frame::fromNormal(ns);
        } else {
            si.uv = Vec2(u, v);  // Mitsuba's fallback parameterization
            // Tangents along the first edge (dp/du of the barycentric parameterization),
            // without the general uv solve.
            const Vec3 s = (p1 - p0) - ns * dot(ns, p1 - p0);
            const float len2 = lengthSquared(s);
            if (len2 > 0 && std::isfinite(len2)) {
                const Vec3 sn = s / std::sqrt(len2);
                si.shading = Frame(sn, cross(ns, sn), ns);
            } else {
                si.shading = Frame::fromNormal(ns);
            }
        }
        si.wo = -ray.d;
        si.shape = this;
        si.primId = primId;
    }

    void prepare() override { tangentFrame_ = bsdf && bsdf->isAnisotropic(); }

    Bounds3 bounds() const override { return bounds_; }
    float surfaceArea() const override { return totalArea_; }
    Closure closure() const override { return Closure::Triangles; }
    const MeshData* worldMesh() const override { return &mesh_; }

    bool mayEnterBox(const Bounds3& box, float planeTolerance) const override {
        if (!Shape::mayEnterBox(box, planeTolerance)) return false;
        for (size_t i = 0; i < mesh_.triangleCount(); ++i) {
            const Vec3 &a = vertex(i, 0), &b = vertex(i, 1), &c = vertex(i, 2);
            if (triangleInBoxFacePlane(a, b, c, box, planeTolerance)) continue;
            if (triangleOverlapsBox(a, b, c, box)) return true;
        }
        return false;
    }

    bool addAreaOnBoxFaces(const Bounds3& box, float tolerance,
                           std::array<double, 6>& areaOnFace) const override {
        std::array<double, 6> area{};
        for (size_t i = 0; i < mesh_.triangleCount(); ++i) {
            const Vec3 &a = vertex(i, 0), &b = vertex(i, 1), &c = vertex(i, 2);
            const int face = boxFaceHoldingTriangle(a, b, c, box, tolerance);
            if (face < 0) return false;
            const float outward = (face & 1) ? 1.0f : -1.0f;
            if (!(faceNormals_[i][face / 2] * outward > 0.5f)) return false;
            area[size_t(face)] += 0.5 * double(length(cross(b - a, c - a)));
        }
        for (size_t f = 0; f < 6; ++f) areaOnFace[f] += area[f];
        return true;
    }

    std::optional<ShapeSample> sampleFrom(const Vec3& ref, Vec2 u) const override {
        if (areaDistribution_.empty()) return std::nullopt;
        float ux = u.x;
        const size_t tri = areaDistribution_.sampleReuse(ux);
        const Vec2 b = squareToUniformTriangle(Vec2(ux, u.y));
        const Vec3& p0 = vertex(tri, 0);
        const Vec3& p1 = vertex(tri, 1);
        const Vec3& p2 = vertex(tri, 2);
        ShapeSample s;
        s.p = p0 * (1.0f - b.x - b.y) + p1 * b.x + p2 * b.y;
        s.n = faceNormals_[tri];
        s.uv = Vec2(b.x, b.y);
        const Vec3 d = s.p - ref;
        const float dist2 = lengthSquared(d);
        const float cosLight = absDot(s.n, d) / std::sqrt(dist2);
        if (!(cosLight > 0) || !(dist2 > 0)) return std::nullopt;
        s.pdf = dist2 / (cosLight * totalArea_);
        return s;
    }

    float pdfFrom(const Vec3& ref, const SurfaceInteraction& hit) const override {
        const Vec3 d = hit.p - ref;
        const float dist2 = lengthSquared(d);
        const float cosLight = absDot(hit.ng, d) / std::sqrt(dist2);
        if (!(cosLight > 0) || totalArea_ <= 0) return 0;
        return dist2 / (cosLight * totalArea_);
    }

private:
    uint32_t index(size_t tri, int k) const { return mesh_.indices[3 * tri + k]; }
    const Vec3& vertex(size_t tri, int k) const { return mesh_.positions[index(tri, k)]; }

    // Shading frame with s along dp/du when the uv mapping is not degenerate (anisotropic
    // BSDFs follow the texture direction, as in Mitsuba), else any frame around n.
    static Frame frameFromUv(const Vec3& n, const Vec3& p0, const Vec3& p1, const Vec3& p2,
                             Vec2 uv0, Vec2 uv1, Vec2 uv2) {
        const Vec2 duv1 = uv1 - uv0, duv2 = uv2 - uv0;
        const float det = duv1.x * duv2.y - duv1.y * duv2.x;
        if (std::fabs(det) > 1e-12f) {
            const Vec3 dpdu = ((p1 - p0) * duv2.y - (p2 - p0) * duv1.y) / det;
            const Vec3 s = dpdu - n * dot(n, dpdu);
            const float len = length(s);
            if (len > 1e-12f && std::isfinite(len)) {
                const Vec3 sn = s / len;
                return Frame(sn, cross(n, sn), n);
            }
        }
        return Frame::fromNormal(n);
    }

    MeshData mesh_;
    std::vector<Vec3> faceNormals_;  // unit, already flipped
    bool flip_;
    bool tangentFrame_ = true;  // shading frame along dp/du (anisotropic BSDFs only)
    float totalArea_ = 0;
    Distribution1D areaDistribution_;
    Bounds3 bounds_;
};

}  // namespace

ShapeRef makeTriangleMesh(MeshData data, const Transform& toWorld, bool flipNormals,
                          bool faceNormals) {
    if (data.indices.size() % 3 != 0)
        throw std::runtime_error("triangle index count not a multiple of 3");
    for (uint32_t i : data.indices)
        if (i >= data.positions.size()) throw std::runtime_error("triangle index out of range");
    return std::make_shared<TriangleMesh>(std::move(data), toWorld, flipNormals, faceNormals);
}

}  // namespace ears
