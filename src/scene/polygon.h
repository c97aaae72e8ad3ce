// Convex polygons in double: a quad's corners and Sutherland–Hodgman clipping. The GPU scene
// clips each quad to the frustum with these; the reference uses them to find where the
// device's visibility may differ from its own.
#pragma once

#include <vector>

#include "scene/scene.h"

namespace halfway::scene {

using Polygon = std::vector<glm::dvec3>;

// The quad's corners relative to `origin`, counter-clockwise seen from the front.
inline Polygon quadCorners(const Quad& quad, const glm::dvec3& origin) {
    const glm::dvec3 c = quad.center - origin;
    const glm::dvec3 u = quad.tangent * (quad.size.x / 2);
    const glm::dvec3 v = glm::cross(quad.normal, quad.tangent) * (quad.size.y / 2);
    return {c - u - v, c + u - v, c + u + v, c - u + v};
}

// The part of a convex polygon where plane(p) ≥ 0; keeps the winding.
template <typename Plane> Polygon clipConvex(const Polygon& polygon, Plane plane) {
    Polygon out;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        const glm::dvec3& a = polygon[i];
        const glm::dvec3& b = polygon[(i + 1) % polygon.size()];
        const double da = plane(a), db = plane(b);
        if (da >= 0) out.push_back(a);
        if ((da >= 0) != (db >= 0)) out.push_back(a + (b - a) * (da / (da - db)));
    }
    return out;
}

// The part of a camera-relative polygon whose view depth (along `forward`) lies in [near, far].
inline Polygon clipToDepthRange(const Polygon& polygon, const glm::dvec3& forward, double near,
                                double far) {
    const Polygon p =
        clipConvex(polygon, [&](const glm::dvec3& v) { return glm::dot(v, forward) - near; });
    return clipConvex(p, [&](const glm::dvec3& v) { return far - glm::dot(v, forward); });
}

} // namespace halfway::scene
