// Building the GPU's view of a scene: every position relative to the camera, in double first.
#include "render/gpu_scene.h"

#include <cmath>

namespace halfway::render {

glm::dmat4 viewProjection(const scene::Camera& camera, int width, int height) {
    scene::CameraFrame axes = scene::cameraFrame(camera);
    // View rotation only: the camera sits at the origin of camera-relative space.
    glm::dmat4 view(1.0);
    for (int c = 0; c < 3; ++c) {
        view[c][0] = axes.right[c];
        view[c][1] = axes.up[c];
        view[c][2] = -axes.forward[c];
    }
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
    return projection * view;
}

namespace {
glm::vec4 toVec4(const glm::dvec3& v, double w = 0.0) {
    return glm::vec4(glm::dvec4(v, w));
}
} // namespace

GpuScene buildGpuScene(const scene::Scene& scene, int width, int height, double gammaValue) {
    GpuScene result;
    const glm::dvec3 eye = scene.camera.position;
    result.frame.viewProjection = glm::mat4(viewProjection(scene.camera, width, height));
    result.frame.background = toVec4(scene.background, 1.0);
    result.frame.params = glm::vec4(float(scene.minLightDistance), float(gammaValue),
                                    float(1.0 / scene.minLightDistance), 0.0f);
    for (std::size_t i = 0; i < scene.lights.size(); ++i) {
        result.frame.lights[i].position = toVec4(scene.lights[i].position - eye, 1.0);
        result.frame.lights[i].color = toVec4(scene.lights[i].color, 1.0);
    }
    for (std::size_t k = 0; k < scene.objects.size(); ++k) {
        const scene::Quad& quad = scene.objects[k];
        const scene::Material& material = quad.material;
        gpu::GpuObject object{};
        object.center = toVec4(quad.center - eye, 1.0);
        object.axisU = toVec4(quad.tangent * (quad.size.x / 2));
        object.axisV = toVec4(glm::cross(quad.normal, quad.tangent) * (quad.size.y / 2));
        object.normal = toVec4(quad.normal);
        object.albedo = toVec4(material.albedo, material.ambient);
        object.specular = toVec4(material.specular.color, material.specular.shininess);
        object.params = glm::vec4(float(quad.uvRepeat.x), float(quad.uvRepeat.y),
                                  material.specular.fromAlbedo ? 1.0f : 0.0f, 0.0f);
        for (std::size_t i = 0; i < scene.lights.size(); ++i) {
            // Light i's height over the plane, in double: N·L = h/d stays exact on the plane.
            double h = glm::dot(quad.normal, scene.lights[i].position - quad.center);
            object.heights[i / 4][i % 4] = float(h);
        }
        result.objects.push_back(object);
        // One-sided: seen from behind (n·(camera − P) ≤ 0, the same for every P of the plane).
        if (glm::dot(quad.normal, eye - quad.center) > 0.0) result.visible.push_back(int(k));
    }
    return result;
}

} // namespace halfway::render
