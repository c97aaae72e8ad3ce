#include "reference/visibility_margin.h"

#include <algorithm>
#include <cmath>

namespace halfway::reference {

using glm::dvec2;
using glm::dvec3;

namespace {
// How far the near and far planes may sit from the scene's: the GPU scene pulls them in by
// 1e-5 relative; ten times that covers it and float rounding.
constexpr double kClipBand = 1e-4;
} // namespace

double VisibilityMargin::Outline::signedDistance(double x, double y) const {
    if (empty) return INFINITY;
    double distance = -INFINITY;
    for (const Line& line : lines)
        distance = std::max(distance, line.nx * x + line.ny * y - line.c);
    return distance;
}

VisibilityMargin::Outline VisibilityMargin::outline(const scene::Polygon& polygon) const {
    Outline out;
    if (polygon.size() < 3) return out;
    std::vector<dvec2> points;
    for (const dvec3& p : polygon) {
        const double depth = glm::dot(p, frame_.forward);
        const double ndcX = glm::dot(p, frame_.right) / (depth * tanY_ * aspect_);
        const double ndcY = glm::dot(p, frame_.up) / (depth * tanY_);
        points.push_back({(ndcX + 1) * width_ / 2, (1 - ndcY) * height_ / 2});
    }
    double area = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const dvec2 a = points[i], b = points[(i + 1) % points.size()];
        area += a.x * b.y - b.x * a.y;
    }
    out.minX = out.maxX = points[0].x;
    out.minY = out.maxY = points[0].y;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const dvec2 a = points[i], b = points[(i + 1) % points.size()];
        out.minX = std::min(out.minX, a.x), out.maxX = std::max(out.maxX, a.x);
        out.minY = std::min(out.minY, a.y), out.maxY = std::max(out.maxY, a.y);
        const dvec2 e = b - a;
        const double length = glm::length(e);
        if (!(length > 1e-12)) continue; // a repeated corner: its neighbours bound the polygon
        // With positive area the inside lies to the left of each edge; seen edge-on (area 0)
        // both sides are outside, which the pair of opposite edges gives.
        const dvec2 n = (area >= 0 ? dvec2(e.y, -e.x) : dvec2(-e.y, e.x)) / length;
        out.lines.push_back({n.x, n.y, glm::dot(n, a)});
    }
    out.empty = out.lines.empty();
    return out;
}

VisibilityMargin::VisibilityMargin(const scene::Scene& scene, int width, int height)
    : frame_(scene::cameraFrame(scene.camera)),
      tanY_(std::tan(glm::radians(scene.camera.fovY) / 2)),
      aspect_(static_cast<double>(width) / height), width_(width), height_(height) {
    const scene::Camera& camera = scene.camera;
    for (const scene::Quad& quad : scene.objects) {
        Projected& o = objects_.emplace_back();
        const dvec3 center = quad.center - camera.position;
        const double nc = glm::dot(quad.normal, center);
        o.facing = nc < 0;
        if (!o.facing) continue;
        const scene::Polygon corners = scene::quadCorners(quad, camera.position);
        auto clipped = [&](double near, double far) {
            return scene::clipToDepthRange(corners, frame_.forward, near, far);
        };
        const scene::Polygon outer =
            clipped(camera.near * (1 - kClipBand), camera.far * (1 + kClipBand));
        o.outer = outline(outer);
        o.inner = outline(clipped(camera.near * (1 + kClipBand), camera.far * (1 - kClipBand)));
        double nearest = INFINITY;
        for (const dvec3& p : outer)
            nearest = std::min(nearest, glm::dot(p, frame_.forward));
        o.invNearest = outer.empty() ? 0 : 1 / nearest;
        // Along the ray through pixel (x, y), dir = f + ndcX·t·aspect·r + ndcY·t·u (dir·f = 1),
        // the plane lies at depth n·centre / n·dir, so 1/depth is affine in x and y.
        const dvec3 n = quad.normal;
        const double nr = glm::dot(n, frame_.right) * tanY_ * aspect_;
        const double nu = glm::dot(n, frame_.up) * tanY_;
        o.a = 2 * nr / width / nc;
        o.b = -2 * nu / height / nc;
        o.c = (glm::dot(n, frame_.forward) - nr + nu) / nc;
    }
}

bool VisibilityMargin::uncertain(int px, int py, int hit) const {
    const double x = px + 0.5, y = py + 0.5, m = kMarginPixels;
    const Projected* seen = hit >= 0 ? &objects_[static_cast<std::size_t>(hit)] : nullptr;
    if (seen && seen->inner.signedDistance(x, y) > -m) return true;
    for (std::size_t k = 0; k < objects_.size(); ++k) {
        const Projected& o = objects_[k];
        if (!o.facing || static_cast<int>(k) == hit || o.outer.empty) continue;
        if (x < o.outer.minX - m || x > o.outer.maxX + m || y < o.outer.minY - m ||
            y > o.outer.maxY + m)
            continue;
        if (o.outer.signedDistance(x, y) >= m) continue; // surely not covering this centre
        if (!seen) return true;
        // Could o be in front of the seen object within the margin? Compare 1/depth (larger
        // is nearer): the float depth buffer resolves it to kDepthEpsilon of either's nearest.
        const double gap = (o.a - seen->a) * x + (o.b - seen->b) * y + (o.c - seen->c);
        const double slope = std::hypot(o.a - seen->a, o.b - seen->b);
        if (gap > -(m * slope + kDepthEpsilon * (o.invNearest + seen->invNearest))) return true;
    }
    return false;
}

} // namespace halfway::reference
