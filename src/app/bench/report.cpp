// report.md: the tables and fits the template's placeholders stand for.
#include "app/bench/report.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "bench_report_template.h" // kReportTemplate, from report_template.md

namespace halfway::app::bench {
namespace {

std::string msCell(const FrameStats& s) {
    return number(s.median, "%.3f") + " [" + number(s.min, "%.3f") + "–" + number(s.max, "%.3f") +
           "]";
}

std::string resultsTable(const std::vector<Row>& rows) {
    std::ostringstream md;
    md << "| sweeps | scene | encoding | decode | specular | shader | lights | size | GPU ms | "
          "scene pass ms | gamma pass ms | wall ms | error at | max code | mean code | PSNR dB | "
          "> 1 code | front |\n";
    md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Row& r : rows) {
        const auto& f = r.figures;
        md << "| " << joinedSweeps(r.sweeps) << " | " << r.scene << " | "
           << encodingLabel(r.config.output) << " | " << scene::name(r.config.decode) << " | "
           << scene::name(r.config.specular) << " | " << scene::name(r.config.shader) << " | "
           << r.lightCount << " | " << r.config.size.text() << " | " << msCell(r.gpu) << " | "
           << msCell(r.scenePass) << " | " << (r.gammaPass ? msCell(*r.gammaPass) : "–") << " | "
           << msCell(r.wall) << " | " << r.errorSize.text() << " | " << f.codeMax << " | "
           << number(f.codeMean, "%.4f") << " | " << number(f.psnr, "%.2f") << " | "
           << number(100 * f.shareOverOneCode, "%.3f") << "% | " << (r.pareto ? "★" : "") << " |\n";
    }
    return md.str();
}

// The fronts, one block per target image, in the order the rows first name them.
std::string paretoList(const std::vector<Row>& rows) {
    std::vector<std::string> targets;
    for (const Row& r : rows)
        if (r.pareto && std::find(targets.begin(), targets.end(), r.target) == targets.end())
            targets.push_back(r.target);
    std::ostringstream md;
    for (const std::string& target : targets) {
        md << "Aiming at " << target << ":\n\n";
        for (const Row& r : rows)
            if (r.pareto && r.target == target)
                md << "- " << r.scene << " " << r.config.size.text() << ": "
                   << encodingLabel(r.config.output) << ", decode " << scene::name(r.config.decode)
                   << ", " << scene::name(r.config.specular) << ", " << r.lightCount << " lights — "
                   << number(r.gpu.median, "%.3f") << " ms, mean code error "
                   << number(r.figures.codeMean, "%.4f") << ", max " << r.figures.codeMax << "\n";
        md << "\n";
    }
    return md.str();
}

// The default configuration's compute rows (rgba16f intermediate) beside the copy.
std::string yardstickTable(const std::vector<Row>& rows, const std::vector<Yardstick>& yardsticks) {
    std::ostringstream md;
    md << "| scene | size | gamma pass (rgba16f intermediate) | gamma pass ms | copy ms | ratio "
          "| copy wall ms |\n|---|---|---|---|---|---|---|\n";
    for (const Yardstick& y : yardsticks)
        for (const Row& r : rows)
            if (r.gammaPass && r.config.size == y.size &&
                r.config.output.intermediate == scene::Intermediate::Rgba16f &&
                r.config.decode == scene::TextureDecode::Hardware && r.config.lights < 0 &&
                r.config.specular == scene::SpecularModel::BlinnPhong)
                md << "| " << r.scene << " | " << y.size.text() << " | "
                   << encodingLabel(r.config.output) << " | " << msCell(*r.gammaPass) << " | "
                   << msCell(y.copy) << " | "
                   << number(r.gammaPass->median / std::max(y.copy.median, 1e-9), "%.2f") << " | "
                   << msCell(y.copyWall) << " |\n";
    return md.str();
}

std::string fitLines(const std::vector<Row>& rows, const std::string& sceneName) {
    std::vector<std::pair<double, double>> perPixel, perLightPixel, uberPerLightPixel;
    for (const Row& r : rows) {
        if (r.scene != sceneName) continue;
        const double pixels = r.config.size.pixels();
        if (r.inSweep("size")) perPixel.emplace_back(pixels, r.gpu.median);
        if (r.inSweep("lights")) perLightPixel.emplace_back(pixels * r.lightCount, r.gpu.median);
        if (r.inSweep("shader-lights"))
            uberPerLightPixel.emplace_back(pixels * r.lightCount, r.gpu.median);
    }
    auto line = [](const char* what, const char* unit, const Fit& fit) {
        if (!fit.slope) return std::string("- ") + what + ": not enough distinct points to fit\n";
        return std::string("- ") + what + ": **" + number(*fit.slope * 1e6, "%.4g") + " ns " +
               unit + "** " + (fit.intercept < 0 ? "− " : "+ ") +
               number(std::abs(fit.intercept), "%.4g") + " ms fixed (least squares over " +
               std::to_string(fit.points) + " points, R² " + number(fit.r2, "%.4f") + ")\n";
    };
    return line("GPU time against pixel count (the size sweep)", "per pixel", fitLine(perPixel)) +
           line("GPU time against light count × pixels (the lights sweep)", "per light-pixel",
                fitLine(perLightPixel)) +
           line("The same for the uber baseline (the shader-lights sweep)", "per light-pixel",
                fitLine(uberPerLightPixel));
}

// The template with each {{name}} replaced by its value, in one pass (a value is never read
// for placeholders); a placeholder without a value is a bug.
std::string fill(std::string_view text, const std::map<std::string, std::string>& values) {
    std::string out;
    for (std::size_t at = 0;;) {
        const std::size_t open = text.find("{{", at);
        out += text.substr(at, open - at);
        if (open == std::string_view::npos) return out;
        const std::size_t close = text.find("}}", open);
        const auto value = values.find(std::string(text.substr(open + 2, close - open - 2)));
        if (close == std::string_view::npos || value == values.end())
            throw std::logic_error("report template: a placeholder without a value at " +
                                   std::to_string(open));
        out += value->second;
        at = close + 2;
    }
}

} // namespace

std::string report(const std::vector<Row>& rows, const ReportInputs& in) {
    std::string scaling;
    for (const auto& name : in.scenes)
        scaling += "### " + name + "\n\n" + fitLines(rows, name) + "\n";
    return fill(
        kReportTemplate,
        {{"device", in.device},
         {"load_before", in.loadBefore},
         {"load_after", in.loadAfter},
         {"frames", std::to_string(in.frames)},
         {"quick", in.quick ? " **--quick run: few frames and small sizes, a smoke test, not a "
                              "measure.**"
                            : ""},
         {"error_pixels", number(in.errorPixels, "%.0f")},
         {"results", resultsTable(rows)},
         {"pareto", paretoList(rows)},
         {"yardstick", yardstickTable(rows, in.yardsticks)},
         {"scaling", scaling},
         {"plot", in.plotted ? "![GPU time against error](speed_vs_error.png)"
                             : "speed_vs_error.png was not drawn (see the warning on stderr)."}});
}

} // namespace halfway::app::bench
