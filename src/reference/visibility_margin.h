// Where a rasterizer may see another object than the reference's ray at a pixel centre.
//
// The reference decides visibility exactly at pixel centres; a device snaps vertices to its
// sub-pixel grid, clips near and far a hair differently and compares depths in float. So a
// pixel whose centre lies within a small distance (in pixels) of any visibility boundary — a
// quad's projected border, its cut by the near or far plane, or the line where two quads'
// depths cross — is uncertain, and counts as an edge pixel. This catches what comparing
// neighbouring pixel centres cannot: a visible sliver thinner than a pixel, which may cover no
// centre in the reference and one on the device.
#pragma once

#include <vector>

#include "scene/polygon.h"

namespace halfway::reference {

class VisibilityMargin {
  public:
    // Pixels within `margin` pixels of a border are uncertain; depths within `depthEpsilon` in
    // the float depth buffer's units (reversed, 1 at near) may compare either way.
    static constexpr double kMarginPixels = 1.0 / 16;
    static constexpr double kDepthEpsilon = 0x1p-20;

    VisibilityMargin(const scene::Scene& scene, int width, int height);

    // True when a device might see something other than `hit` (an object index, −1 for the
    // background) at the centre of pixel (x, y).
    bool uncertain(int x, int y, int hit) const;

  private:
    // A convex polygon in pixel coordinates as the lines of its edges, normals pointing out.
    struct Outline {
        struct Line {
            double nx, ny, c; // n·p − c: signed distance in pixels, positive outside
        };
        std::vector<Line> lines;
        bool empty = true;
        double minX = 0, minY = 0, maxX = 0, maxY = 0;
        // Negative inside, positive outside: the largest distance to an edge's line, which
        // for a convex polygon never exceeds the true distance to it.
        double signedDistance(double x, double y) const;
    };
    struct Projected {
        bool facing = false;
        Outline inner, outer;       // clipped to the near/far range narrowed and widened
        double a = 0, b = 0, c = 0; // 1/depth = a·x + b·y + c over the quad's plane
        double invNearest = 0;      // 1/depth of its nearest visible point
    };
    Outline outline(const scene::Polygon& polygon) const;

    std::vector<Projected> objects_;
    scene::CameraFrame frame_;
    double tanY_ = 0, aspect_ = 0;
    int width_ = 0, height_ = 0;
};

} // namespace halfway::reference
