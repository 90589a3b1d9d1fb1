// createShape: the shape plugins by scene-file type, with the BSDF, area light and media
// the loader attached to the element.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "scene/factories.h"
#include "scene/loader/mesh_io.h"
#include "scene/loader/properties_impl.h"
#include "scene/mesh_data.h"
#include "scene/shapes/shapes.h"

namespace ears {

namespace {

std::string joined(const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
    return s;
}

bool isKnownBsdf(const std::string& type) {
    const std::vector<std::string>& known = knownBsdfTypes();
    return std::find(known.begin(), known.end(), type) != known.end();
}

// The BSDF a shape gets when the file gives none. Mitsuba 0.5 makes emitters black and
// leaves medium boundaries index-matched; otherwise (and in Mitsuba 3) it is a diffuse
// BSDF with the diffuse plugin's default reflectance.
BsdfRef defaultBsdf(const Properties& shapeProps, bool isEmitter, bool isMediumBoundary) {
    const bool mitsuba05 = shapeProps.impl().sceneMajorVersion < 2;
    if (isMediumBoundary && isKnownBsdf("null")) {
        Properties p("bsdf", "null", shapeProps.location());
        return createBsdf(p);
    }
    Properties p("bsdf", "diffuse", shapeProps.location());
    if (mitsuba05 && isEmitter) {
        Param black;
        black.name = "reflectance";
        black.tag = "rgb";
        black.kind = ParamKind::Rgb;
        black.text.assign(1, '0');  // (assigning "0" trips a GCC 12 -Wrestrict false positive)
        black.rgb = Rgb(0.0f);
        p.impl().addParam(black);
    }
    return createBsdf(p);
}

// Every reader's output is checked here once: NaN or infinite vertex data (binary PLY and
// .serialized files carry raw floats) and indices past the vertex arrays would reach
// Embree or the shading code as garbage.
void checkMeshData(const MeshData& mesh, const std::string& path) {
    auto bad = [&](const std::string& what, size_t i) {
        throw InputError(path + ": " + what + " of vertex " + std::to_string(i) +
                         " is not a finite number");
    };
    for (size_t i = 0; i < mesh.positions.size(); ++i)
        if (!isFinite(mesh.positions[i])) bad("the position", i);
    for (size_t i = 0; i < mesh.normals.size(); ++i)
        if (!isFinite(mesh.normals[i])) bad("the normal", i);
    for (size_t i = 0; i < mesh.uvs.size(); ++i)
        if (!std::isfinite(mesh.uvs[i].x) || !std::isfinite(mesh.uvs[i].y)) bad("the uv", i);
    for (size_t t = 0; t < mesh.indices.size(); ++t)
        if (mesh.indices[t] >= mesh.positions.size())
            throw InputError(path + ": triangle " + std::to_string(t / 3) + " refers to vertex " +
                             std::to_string(mesh.indices[t]) + " of " +
                             std::to_string(mesh.positions.size()));
}

MeshData readMeshFile(const Properties& props, const std::string& type, bool* fileFaceNormals) {
    const std::string path = props.resolvePath(props.getString({"filename"}));
    try {
        MeshData mesh;
        if (type == "obj") {
            mesh = readObjMesh(path);
            // Mitsuba flips OBJ texture coordinates by default (flip_tex_coords): OBJ puts
            // v = 0 at the image's bottom, Mitsuba's textures at its top.
            if (props.getBool({"flip_tex_coords", "flipTexCoords"}, true))
                for (Vec2& uv : mesh.uvs) uv.y = 1.0f - uv.y;
        } else if (type == "ply") {
            mesh = readPlyMesh(path);
        } else {
            mesh = readSerializedMesh(path, props.getInt({"shape_index", "shapeIndex"}, 0),
                                      fileFaceNormals);
        }
        checkMeshData(mesh, path);
        return mesh;
    } catch (const InputError& e) {
        props.fail(e.what());
    }
}

ShapeRef makeShapeGeometry(const Properties& props) {
    const std::string& type = props.pluginType();
    const Transform toWorld = props.getTransform({"to_world", "toWorld"});
    const bool flip = props.getBool({"flip_normals", "flipNormals"}, false);
    if (type == "obj" || type == "ply" || type == "serialized") {
        bool fileFaceNormals = false;
        MeshData mesh = readMeshFile(props, type, &fileFaceNormals);
        const bool faceNormals =
            props.getBool({"face_normals", "faceNormals"}, false) || fileFaceNormals;
        // Like Mitsuba, a mesh file without normals is shaded smoothly unless face_normals.
        if (!faceNormals && mesh.normals.empty()) computeVertexNormals(mesh);
        return makeTriangleMesh(std::move(mesh), toWorld, flip, faceNormals);
    }
    if (type == "rectangle") return makeTriangleMesh(makeRectangleMesh(), toWorld, flip, false);
    if (type == "cube") return makeTriangleMesh(makeCubeMesh(), toWorld, flip, true);
    if (type == "sphere") {
        const Vec3 center = props.getPoint({"center"}, Vec3(0.0f));
        const float radius = props.getFloat({"radius"}, 1.0f);
        if (!(radius > 0)) props.failParam("radius", "expected a positive radius");
        const float sx = length(toWorld.applyVector(Vec3(1, 0, 0)));
        const float sy = length(toWorld.applyVector(Vec3(0, 1, 0)));
        const float sz = length(toWorld.applyVector(Vec3(0, 0, 1)));
        if (std::fabs(sx - sy) > 1e-4f * sx || std::fabs(sx - sz) > 1e-4f * sx)
            props.warn("a sphere's to_world must scale uniformly; the x-axis scale " +
                       std::to_string(sx) + " is used for the radius");
        return makeSphere(center, radius, toWorld, flip);
    }
    if (type == "disk") return makeDisk(toWorld, flip);
    props.fail("unknown shape type '" + type + "' (known: " + joined(knownShapeTypes()) + ")");
}

}  // namespace

const std::vector<std::string>& knownShapeTypes() {
    static const std::vector<std::string> types = {"obj",  "ply",    "serialized", "rectangle",
                                                   "cube", "sphere", "disk"};
    return types;
}

ShapeRef createShape(const Properties& props) {
    ShapeRef shape = makeShapeGeometry(props);
    shape->interior = props.getMedium("interior");
    shape->exterior = props.getMedium("exterior");
    shape->emitter = props.getEmitter();
    const auto bsdfCount = std::count_if(props.impl().children.begin(), props.impl().children.end(),
                                         [](const Child& c) { return c.tag == "bsdf"; });
    if (bsdfCount > 1) props.warn("more than one BSDF given; the first one is used");
    shape->bsdf = props.getBsdf();
    if (!shape->bsdf)
        shape->bsdf = defaultBsdf(props, shape->emitter != nullptr,
                                  shape->interior != nullptr || shape->exterior != nullptr);
    if (!props.id().empty()) {
        shape->name = props.id();
    } else if (props.has({"filename"})) {
        shape->name = std::filesystem::path(props.getString({"filename"})).filename().string();
    } else {
        shape->name = props.pluginType();
    }
    return shape;
}

}  // namespace ears
