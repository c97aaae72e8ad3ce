// The rows' analysis and their CSV.
#include "app/bench/results.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "base/error.h"
#include "shading/shading_constants.h"

namespace halfway::app::bench {

bool Row::inSweep(const std::string& sweep) const {
    return std::find(sweeps.begin(), sweeps.end(), sweep) != sweeps.end();
}

namespace {

// What image a row aims at (markPareto): its scene, size, lights, specular model, the curve its
// encoding approximates and the decode its texture decode approximates.
std::string targetImage(const Row& r) {
    const scene::ResolvedOutput& o = r.config.output;
    const scene::GammaImplies implies = scene::implies(o.gamma);
    std::string encoding = "off";
    if (implies.shaderEncodes || implies.computePass) {
        const int curve = shading::targetTransferConstant(o.transfer);
        encoding = curve == shading::kTransferPower ? "power" + number(o.gammaValue, "%g") : "srgb";
    }
    if (implies.srgbAttachment) encoding = implies.shaderEncodes ? "srgb of " + encoding : "srgb";
    return r.scene + " " + r.config.size.text() + ", " + std::to_string(r.lightCount) +
           " lights, " + std::string(scene::name(r.config.specular)) + ", encoding " + encoding +
           ", decode " + std::string(scene::name(shading::targetTextureDecode(r.config.decode)));
}

} // namespace

void markPareto(std::vector<Row>& rows) {
    for (Row& r : rows)
        r.target = targetImage(r);
    for (Row& r : rows) {
        r.pareto = std::none_of(rows.begin(), rows.end(), [&](const Row& o) {
            if (&o == &r || o.target != r.target) return false;
            const double ot = o.gpu.median, rt = r.gpu.median;
            const double oe = o.figures.codeMean, re = r.figures.codeMean;
            return ot <= rt && oe <= re &&
                   (ot < rt || oe < re || o.figures.codeMax < r.figures.codeMax);
        });
    }
}

Fit fitLine(const std::vector<std::pair<double, double>>& xy) {
    Fit fit{.points = xy.size()};
    if (xy.size() < 2) return fit;
    double n = double(xy.size()), sx = 0, sy = 0;
    for (auto [x, y] : xy) {
        sx += x;
        sy += y;
    }
    const double mx = sx / n, my = sy / n;
    double sxx = 0, sxy = 0, syy = 0;
    for (auto [x, y] : xy) {
        sxx += (x - mx) * (x - mx);
        sxy += (x - mx) * (y - my);
        syy += (y - my) * (y - my);
    }
    if (sxx <= 0) return fit;
    fit.slope = sxy / sxx;
    fit.intercept = my - *fit.slope * mx;
    fit.r2 = syy > 0 ? (sxy * sxy) / (sxx * syy) : 1;
    return fit;
}

std::string number(double value, const char* format) {
    if (!std::isfinite(value)) throwIo("bench: a non-finite figure reached the results");
    char text[64];
    std::snprintf(text, sizeof text, format, value);
    return text;
}

std::string joinedSweeps(const std::vector<std::string>& sweeps) {
    std::string out;
    for (const auto& s : sweeps)
        out += (out.empty() ? "" : ";") + s;
    return out;
}

namespace {

constexpr const char* kCsvHeader =
    "scene,sweeps,encoding,gamma,transfer,gamma_value,intermediate,texture_decode,specular,"
    "shader,lights,width,height,frames,gpu_median_ms,gpu_min_ms,gpu_max_ms,wall_median_ms,"
    "wall_min_ms,wall_max_ms,scene_median_ms,scene_min_ms,scene_max_ms,gamma_median_ms,"
    "gamma_min_ms,gamma_max_ms,error_width,error_height,code_max,code_mean,psnr_db,"
    "share_over_1_code,pareto,target";

} // namespace

std::string csv(const std::vector<Row>& rows) {
    std::string out = kCsvHeader;
    out += "\n"; // not std::string(...) + "\n": GCC 12 warns falsely on it (-Wstringop-overread)
    for (const Row& r : rows) {
        const auto& o = r.config.output;
        const auto& f = r.figures;
        std::vector<std::string> fields = {r.scene,
                                           joinedSweeps(r.sweeps),
                                           encodingLabel(o),
                                           std::string(scene::name(o.gamma)),
                                           std::string(scene::name(o.transfer)),
                                           number(o.gammaValue),
                                           std::string(scene::name(o.intermediate)),
                                           std::string(scene::name(r.config.decode)),
                                           std::string(scene::name(r.config.specular)),
                                           std::string(scene::name(r.config.shader)),
                                           std::to_string(r.lightCount),
                                           std::to_string(r.config.size.width),
                                           std::to_string(r.config.size.height),
                                           std::to_string(r.frames)};
        for (const FrameStats& s : {r.gpu, r.wall, r.scenePass})
            for (double v : {s.median, s.min, s.max})
                fields.push_back(number(v));
        for (int i = 0; i < 3; ++i) // a frame without a gamma pass leaves its fields empty
            fields.push_back(r.gammaPass ? number(i == 0   ? r.gammaPass->median
                                                  : i == 1 ? r.gammaPass->min
                                                           : r.gammaPass->max)
                                         : "");
        for (std::string v :
             {std::to_string(r.errorSize.width), std::to_string(r.errorSize.height),
              std::to_string(f.codeMax), number(f.codeMean), number(f.psnr),
              number(f.shareOverOneCode), std::string(r.pareto ? "yes" : "no"),
              "\"" + r.target + "\""}) // the one field with commas: quoted (RFC 4180)
            fields.push_back(v);
        std::string line;
        for (const auto& field : fields)
            line += (line.empty() ? "" : ",") + field;
        out += line + "\n";
    }
    return out;
}

} // namespace halfway::app::bench
