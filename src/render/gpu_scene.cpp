// Building the GPU's view of a scene: every position relative to the camera, in double first.
#include "render/gpu_scene.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "scene/polygon.h"

namespace halfway::render {

namespace {

// The view rotation only: the camera sits at the origin of camera-relative space.
glm::dmat4 viewRotation(const scene::Camera& camera) {
    scene::CameraFrame axes = scene::cameraFrame(camera);
    glm::dmat4 view(1.0);
    for (int c = 0; c < 3; ++c) {
        view[c][0] = axes.right[c];
        view[c][1] = axes.up[c];
        view[c][2] = -axes.forward[c];
    }
    return view;
}

glm::dmat4 projectionOf(const scene::Camera& camera, int width, int height) {
    double t = std::tan(glm::radians(camera.fovY) / 2.0);
    double aspect = double(width) / double(height);
    double n = camera.near, f = camera.far;
    glm::dmat4 projection(0.0);
    projection[0][0] = 1.0 / (t * aspect);
    projection[1][1] = -1.0 / t; // Vulkan clip space: y down
    // depth = a + b / distance with depth(near) = 1, depth(far) = 0.
    projection[2][2] = n / (f - n);     // −a, times z_view = −distance
    projection[3][2] = n * f / (f - n); // b
    projection[2][3] = -1.0;            // w = distance
    return projection;
}

} // namespace

glm::dmat4 viewProjection(const scene::Camera& camera, int width, int height) {
    return projectionOf(camera, width, height) * viewRotation(camera);
}

namespace {

using scene::clipConvex;
using scene::Polygon;

// The quad's corners (camera-relative, counter-clockwise from the front) clipped in double to
// the view frustum: the near and far planes pulled in by a hair, so that float rounding cannot
// push a vertex back out, and the sides widened 16 times. That bounds a huge quad's coordinates
// for the rasterizer yet leaves an ordinary quad uncut at the sides: a cut near the view makes
// thin triangles whose float attribute planes put textured pixels off (figures in
// docs/accuracy.md, "Huge quads and the near plane").
Polygon clipToFrustum(const Polygon& corners, const scene::Camera& camera, int width, int height) {
    const scene::CameraFrame axes = scene::cameraFrame(camera);
    const double ty = std::tan(glm::radians(camera.fovY) / 2.0) * 16.0;
    const double tx = ty * double(width) / double(height);
    const double near = camera.near * (1 + 1e-5), far = camera.far * (1 - 1e-5);
    auto depth = [&](const glm::dvec3& p) { return glm::dot(p, axes.forward); };
    auto x = [&](const glm::dvec3& p) { return glm::dot(p, axes.right); };
    auto y = [&](const glm::dvec3& p) { return glm::dot(p, axes.up); };
    Polygon p = scene::clipToDepthRange(corners, axes.forward, near, far);
    p = clipConvex(p, [&](const glm::dvec3& v) { return depth(v) * tx - x(v); });
    p = clipConvex(p, [&](const glm::dvec3& v) { return depth(v) * tx + x(v); });
    p = clipConvex(p, [&](const glm::dvec3& v) { return depth(v) * ty - y(v); });
    p = clipConvex(p, [&](const glm::dvec3& v) { return depth(v) * ty + y(v); });
    return p;
}

glm::vec4 toVec4(const glm::dvec3& v, double w = 0.0) {
    return glm::vec4(glm::dvec4(v, w));
}
} // namespace

GpuScene buildGpuScene(const scene::Scene& scene, int width, int height) {
    GpuScene result;
    const glm::dvec3 eye = scene.camera.position;
    result.frame.viewProjection = glm::mat4(viewProjection(scene.camera, width, height));
    result.projection = projectionOf(scene.camera, width, height);
    result.view = viewRotation(scene.camera) * glm::translate(glm::dmat4(1.0), -eye);
    for (std::size_t i = 0; i < scene.lights.size(); ++i)
        result.frame.lightColors[i] = toVec4(scene.lights[i].color, 1.0);
    for (std::size_t k = 0; k < scene.objects.size(); ++k) {
        const scene::Quad& quad = scene.objects[k];
        const scene::Material& material = quad.material;
        gpu::GpuObject object{};
        object.albedo = toVec4(material.albedo, material.ambient);
        object.specular = toVec4(material.specular.color, material.specular.shininess);
        // One-sided: seen from behind (n·(camera − P) ≤ 0, the same for every P of the plane).
        const glm::dvec3 c = quad.center - eye, n = quad.normal, t = quad.tangent,
                         b = glm::cross(n, t);
        const double cameraHeight = -glm::dot(n, c);
        const Polygon polygon = cameraHeight > 0.0 ? clipToFrustum(scene::quadCorners(quad, eye),
                                                                   scene.camera, width, height)
                                                   : Polygon{};
        // The origin of the quad's frame (camera-relative), in its plane. Float positions
        // relative to an origin carry errors of ~6e-8 times their distance from it, so the
        // centre serves a quad whose visible part is small against the camera's distance from
        // its plane (a tiny quad seen from afar), and the foot of the camera every other (a
        // floor seen from close by, whose near pixels are near the camera).
        double extent = 0;
        for (const glm::dvec3& p : polygon)
            extent = std::max(extent, glm::length(p - c));
        const glm::dvec3 origin = extent < cameraHeight ? c : -cameraHeight * n;
        auto inFrame = [&](const glm::dvec3& p) {
            return glm::dvec2(glm::dot(p - origin, t), glm::dot(p - origin, b));
        };
        object.camera =
            glm::vec4(glm::dvec4(inFrame(glm::dvec3(0)), cameraHeight, material.normalStrength));
        for (std::size_t i = 0; i < scene.lights.size(); ++i) {
            // Light i's height over the plane, in double: N·L = h/d stays exact on the plane.
            const glm::dvec3 light = scene.lights[i].position - eye;
            object.lights[i] = glm::vec4(glm::dvec4(inFrame(light), glm::dot(n, light - c), 0.0));
        }
        // Strip order of a convex polygon: 0, 1, n−1, 2, n−2, … keeps every triangle's winding.
        const int count = int(polygon.size());
        for (int i = 0, lo = 1, hi = count - 1; i < count; ++i) {
            const int corner = i == 0 ? 0 : (i % 2 == 1 ? lo++ : hi--);
            const glm::dvec3& p = polygon[std::size_t(corner)];
            const glm::dvec2 uv{(glm::dot(p - c, t) / quad.size.x + 0.5) * quad.uvRepeat.x,
                                (glm::dot(p - c, b) / quad.size.y + 0.5) * quad.uvRepeat.y};
            object.polygon[i] = toVec4(p, 1.0);
            object.polygonPlane[i] = glm::vec4(glm::dvec4(inFrame(p), uv));
        }
        result.objects.push_back(object);
        result.vertexCount.push_back(count);
        if (count >= 3) result.visible.push_back(int(k));
    }
    return result;
}

} // namespace halfway::render
