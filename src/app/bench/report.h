// halfway bench's report.md: the template's prose (bench/report_template.md, built in) with the
// run's figures and tables filled in.
#pragma once

#include <string>
#include <vector>

#include "app/bench/results.h"

namespace halfway::app::bench {

// The gamma pass's yardstick at one size: the plain copy of the same bytes.
struct Yardstick {
    Size size;
    FrameStats copy, copyWall;
};

struct ReportInputs {
    std::string device, loadBefore, loadAfter;
    std::vector<std::string> scenes;
    int frames = 0;
    bool quick = false;
    double errorPixels = 0;
    std::vector<Yardstick> yardsticks;
    bool plotted = false;
};

std::string report(const std::vector<Row>& rows, const ReportInputs& in);

} // namespace halfway::app::bench
