// halfway bench's measured rows, the analysis over them (Pareto front, least-squares fits) and
// results.csv.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/bench/plan.h"
#include "app/frame_stats.h"
#include "reference/compare.h"

namespace halfway::app::bench {

struct Row {
    std::string scene;
    std::vector<std::string> sweeps;
    Config config;
    int lightCount = 0; // what was rendered
    int frames = 0;
    FrameStats gpu, wall, scenePass;
    std::optional<FrameStats> gammaPass;
    Size errorSize;
    reference::ErrorFigures figures;
    bool pareto = false;
    std::string target; // the image the row aims at (markPareto); rows compete only within one

    bool inSweep(const std::string& sweep) const;
};

// Sets `pareto` on the rows no other row of the same image beats in GPU median time and mean
// code error (ties broken by max code error). Rows render the same image when they share the
// scene, size, lights and specular model and aim at the same encoding and decode: an
// approximation (srgb-near, after-filter, the sRGB attachment's own encoder) competes with the
// exact way to its image, not with `off` or `none`, which are exact to a different one.
void markPareto(std::vector<Row>& rows);

// Least squares y = a + b·x; b is nullopt without two distinct x.
struct Fit {
    std::optional<double> slope;
    double intercept = 0, r2 = 0;
    std::size_t points = 0;
};
Fit fitLine(const std::vector<std::pair<double, double>>& xy);

// A CSV or report number; a non-finite value would be a bug in the bench, never a field.
std::string number(double value, const char* format = "%.6g");

// "encoding;size": the sweeps a row belongs to.
std::string joinedSweeps(const std::vector<std::string>& sweeps);

// results.csv: the documented header, one line per row.
std::string csv(const std::vector<Row>& rows);

} // namespace halfway::app::bench
