// The grader: references once per case, the learner's images against them, then against the
// known mistakes' images (from the disk cache, or rendered and cached).
#include "app/exercise/grader.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "app/data_dir.h"
#include "app/version.h"
#include "base/error.h"
#include "reference/compare.h"
#include "render/renderer.h"

namespace halfway::app::exercise {
namespace {

namespace fs = std::filesystem;

// FNV-1a: a cache key, not a defence against anyone.
std::uint64_t hashText(std::string_view text, std::uint64_t h = 1469598103934665603ull) {
    for (unsigned char c : text)
        h = (h ^ c) * 1099511628211ull;
    return h;
}

std::string hex(std::uint64_t value) {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
    return text;
}

// Everything a case changes, so that its cached images follow the table.
std::string caseKey(const Case& c) {
    std::ostringstream key;
    key.precision(17);
    auto vec = [&](const glm::dvec3& v) { key << v.x << ',' << v.y << ',' << v.z << ';'; };
    key << c.name << ';';
    if (c.camera) {
        vec(c.camera->position);
        vec(c.camera->target);
        vec(c.camera->up);
        key << c.camera->fovY << ';';
    }
    if (c.light) vec(*c.light);
    vec(c.lightOffset);
    if (c.shininess) key << *c.shininess;
    return key.str();
}

// The largest channel difference over the pixels the comparison counts (not next to an edge).
int peakDifference(const image::Image8& a, const image::Image8& b, const reference::Result& ref) {
    int peak = 0;
    const std::size_t pixels = std::size_t(a.width) * std::size_t(a.height);
    for (std::size_t i = 0; i < pixels; ++i) {
        if (!ref.edge.empty() && ref.edge[i]) continue;
        for (std::size_t ch = 0; ch < 3; ++ch)
            peak = std::max(peak, std::abs(int(a.rgba[4 * i + ch]) - int(b.rgba[4 * i + ch])));
    }
    return peak;
}

// The linear value whose display code is `code` under `output`: the middle of the interval that
// encodes to it (encodeCode rises with the value). 255 is open above: its interval's start.
double decodeCode(int code, const scene::ResolvedOutput& output) {
    auto lowest = [&](int c) { // the least value that encodes to c or more
        double lo = 0, hi = 1;
        if (reference::encodeCode(0, output) >= c) return 0.0;
        for (int i = 0; i < 50; ++i) {
            const double mid = 0.5 * (lo + hi);
            (reference::encodeCode(mid, output) >= c ? hi : lo) = mid;
        }
        return hi;
    };
    if (code >= 255) return lowest(255);
    return 0.5 * (lowest(code) + lowest(code + 1));
}

std::string fixed(double value, int digits = 3) {
    char text[32];
    std::snprintf(text, sizeof text, "%.*f", digits, value);
    return text;
}

std::string codes(const std::array<int, 3>& c) {
    return std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(c[2]);
}

std::array<int, 3> codeAt(const image::Image8& image, int x, int y) {
    const std::size_t p = 4 * (std::size_t(y) * std::size_t(image.width) + std::size_t(x));
    return {image.rgba[p], image.rgba[p + 1], image.rgba[p + 2]};
}

} // namespace

fs::path defaultCacheDirectory() {
    if (const char* dir = std::getenv("HALFWAY_CACHE_DIR"); dir && *dir) return dir;
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
        return fs::path(xdg) / "halfway";
    if (const char* home = std::getenv("HOME"); home && *home)
        return fs::path(home) / ".cache" / "halfway";
    return {};
}

// The reference of `ref` (rendered without its envelope) with the envelope where `display`'s
// codes differ from the reference's: the comparison of codes needs it nowhere else, and on a
// floor with maps it is most of the reference's cost (docs/exercises.md).
reference::Result envelopeWhereDiffers(const ReferenceImage& ref, const image::Image8& display) {
    reference::Result result = ref.result;
    std::vector<std::uint8_t> differs(std::size_t(result.width) * result.height, 0);
    for (std::size_t p = 0; p < differs.size(); ++p)
        for (int c = 0; c < 3; ++c)
            differs[p] |= display.rgba[4 * p + c] != ref.display.rgba[4 * p + c];
    reference::addEnvelope(ref.scene, ref.options, result, differs);
    return result;
}

Prepared prepareCase(const Exercise& exercise, const Case& c) {
    Prepared p = prepare((sceneDirectory() / exercise.scene).string(), exercise.settings);
    if (c.camera) p.scene.camera = *c.camera;
    if (c.light && !p.scene.lights.empty()) p.scene.lights[0].position = *c.light;
    for (auto& light : p.scene.lights)
        light.position += c.lightOffset;
    if (c.shininess)
        for (auto& object : p.scene.objects)
            object.material.specular.shininess = *c.shininess;
    return p;
}

Grader::Grader(const vk::Context& context, const Exercise& exercise, GradeOptions options)
    : context_(context), exercise_(exercise), options_(std::move(options)), resources_(context) {
    for (const Case& c : exercise.cases) {
        Prepared p = prepareCase(exercise, c);
        scene::ResolvedOutput device = p.output;
        device.view = scene::View::Final; // a learner's shader draws what it draws
        // The envelope is added per check, where the learner's codes differ (grade()).
        cases_.push_back({renderReference(context, std::move(p.scene), p.output, options_.width,
                                          options_.height, false),
                          device});
    }
    mistakes_.assign(exercise.mistakes.size(),
                     std::vector<std::optional<image::Image8>>(exercise.cases.size()));
    if (options_.cache.empty()) return;
    std::ostringstream key;
    key << versionText() << '\n'
        << context.properties.deviceName.data() << ' ' << context.properties.driverVersion << '\n'
        << exercise.name << " v" << exercise.version << ' ' << options_.width << 'x'
        << options_.height;
    cacheFolder_ = options_.cache / "exercises" / exercise.name / hex(hashText(key.str()));
    for (const Mistake& mistake : exercise.mistakes)
        sourceHashes_.push_back(hashText(fileText(mistakeFile(exercise, mistake))));
    envelopes_.resize(cases_.size());
}

std::optional<image::Image8> Grader::cachedImage(const fs::path& file) const {
    std::error_code ec;
    if (file.empty() || !fs::is_regular_file(file, ec)) return std::nullopt;
    try {
        image::Image8 image = image::readPng(file);
        if (image.width == options_.width && image.height == options_.height) return image;
    } catch (const Error&) {
        // A damaged cache file is made again by the caller.
    }
    return std::nullopt;
}

void Grader::keep(const fs::path& file, const image::Image8& image, const char* what) const {
    if (file.empty()) return;
    try {
        fs::create_directories(file.parent_path());
        image::writePng(file, image);
    } catch (const std::exception& e) {
        // Without a cache the check still works; it makes the image again every time.
        if (options_.verbose)
            std::fprintf(stderr, "halfway: the %s cache is not written: %s\n", what, e.what());
    }
}

fs::path Grader::envelopeFile(std::size_t c, const char* side) const {
    const Case& spec = exercise_.cases[c];
    return cacheFolder_ /
           ("envelope-" + spec.name + "-" + hex(hashText(caseKey(spec))) + "-" + side + ".png");
}

const Grader::EnvelopeCodes& Grader::envelopeCodes(std::size_t c) {
    std::optional<EnvelopeCodes>& slot = envelopes_[c];
    if (slot) return *slot;
    const fs::path lowFile = envelopeFile(c, "low"), highFile = envelopeFile(c, "high");
    std::optional<image::Image8> low = cachedImage(lowFile), high = cachedImage(highFile);
    if (low && high) {
        if (options_.verbose)
            std::fprintf(stderr, "halfway: envelope of %s: cached in %s\n",
                         exercise_.cases[c].name.c_str(), lowFile.c_str());
        return slot.emplace(EnvelopeCodes{std::move(*low), std::move(*high)});
    }
    const ReferenceImage& ref = cases_[c].reference;
    reference::Result result = ref.result;
    const std::vector<std::uint8_t> everywhere(std::size_t(result.width) * result.height, 1);
    reference::addEnvelope(ref.scene, ref.options, result, everywhere);
    EnvelopeCodes codes{ref.display, ref.display};
    for (std::size_t p = 0; p < everywhere.size(); ++p)
        for (std::size_t ch = 0; ch < 3; ++ch) {
            const std::size_t i = 3 * p + ch;
            codes.low.rgba[4 * p + ch] =
                std::uint8_t(reference::encodeCode(result.radianceLow[i], ref.options.output));
            codes.high.rgba[4 * p + ch] =
                std::uint8_t(reference::encodeCode(result.radianceHigh[i], ref.options.output));
        }
    keep(lowFile, codes.low, "envelope's");
    keep(highFile, codes.high, "envelope's");
    if (options_.verbose)
        std::fprintf(stderr, "halfway: envelope of %s: worked out\n",
                     exercise_.cases[c].name.c_str());
    return slot.emplace(std::move(codes));
}

reference::Result Grader::withEnvelope(std::size_t c, const image::Image8& display) {
    const ReferenceImage& ref = cases_[c].reference;
    if (cacheFolder_.empty()) return envelopeWhereDiffers(ref, display);
    const EnvelopeCodes& codes = envelopeCodes(c);
    // Each code as a value that encodes to it: the comparison reads the envelope's codes only.
    std::array<double, 256> value{};
    for (int code = 0; code < 256; ++code)
        value[std::size_t(code)] = decodeCode(code, ref.options.output);
    reference::Result result = ref.result;
    result.radianceLow.resize(result.radiance.size());
    result.radianceHigh.resize(result.radiance.size());
    for (std::size_t p = 0; p < result.radiance.size() / 3; ++p)
        for (std::size_t ch = 0; ch < 3; ++ch) {
            result.radianceLow[3 * p + ch] = value[codes.low.rgba[4 * p + ch]];
            result.radianceHigh[3 * p + ch] = value[codes.high.rgba[4 * p + ch]];
        }
    return result;
}

image::Image8 Grader::render(const std::shared_ptr<const render::ForwardShading>& shading,
                             std::size_t c, image::ImageF* linear) {
    if (std::find(shadings_.begin(), shadings_.end(), shading) == shadings_.end())
        shadings_.push_back(shading);
    const scene::Scene& scene = cases_[c].reference.scene;
    render::RenderOutput out = render::Renderer(context_, resources_.resources(scene), scene,
                                                {.width = options_.width,
                                                 .height = options_.height,
                                                 .output = cases_[c].deviceOutput,
                                                 .readDisplay = true,
                                                 .readLinear = linear != nullptr,
                                                 .file = shading})
                                   .render(1);
    if (linear) *linear = std::move(out.linear);
    return std::move(out.display);
}

// The cache's folder is keyed by what decides the images besides the mistake's file and the case:
// halfway's build, the device and driver, the exercise's version and the size; a file's name
// hashes the mistake's source and the case.
// Both are worked out once, in the constructor (cacheFolder_, sourceHashes_).
fs::path Grader::cacheFile(const Mistake& mistake, std::size_t c) const {
    if (cacheFolder_.empty()) return {};
    const std::size_t m = std::size_t(&mistake - exercise_.mistakes.data());
    const std::uint64_t file = hashText(caseKey(exercise_.cases[c]), sourceHashes_[m]);
    return cacheFolder_ / (mistake.id + "-" + exercise_.cases[c].name + "-" + hex(file) + ".png");
}

const image::Image8& Grader::mistakeImage(const Mistake& mistake, std::size_t c) {
    const std::size_t m = std::size_t(&mistake - exercise_.mistakes.data());
    std::optional<image::Image8>& slot = mistakes_[m][c];
    if (slot) return *slot;
    const fs::path cached = cacheFile(mistake, c);
    if (std::optional<image::Image8> image = cachedImage(cached)) {
        if (options_.verbose)
            std::fprintf(stderr, "halfway: %s: cached in %s\n", mistake.id.c_str(), cached.c_str());
        return slot.emplace(std::move(*image));
    }
    // Every missing case of a mistake is rendered at once: its shading is compiled once.
    const auto shading = loadFileShading({.fragment = mistakeFile(exercise_, mistake)}, false);
    for (std::size_t k = 0; k < exercise_.cases.size(); ++k) {
        if (mistakes_[m][k]) continue;
        mistakes_[m][k] = render(shading, k, nullptr);
        keep(cacheFile(mistake, k), *mistakes_[m][k], "mistakes'");
    }
    if (options_.verbose) std::fprintf(stderr, "halfway: %s: rendered\n", mistake.id.c_str());
    return *slot;
}

Verdict Grader::grade(const std::shared_ptr<const render::ForwardShading>& shading) {
    Verdict v;
    v.pass = true;
    for (std::size_t c = 0; c < cases_.size(); ++c) {
        const ReferenceImage& ref = cases_[c].reference;
        CaseResult r{.spec = &exercise_.cases[c]};
        image::ImageF linear;
        r.display = render(shading, c, &linear);
        if (options_.abandon && options_.abandon())
            throw Error(ExitCode::Timeout, "a frame of the shader ran past --timeout");
        const reference::Result result = withEnvelope(c, r.display);
        r.figures = reference::compareImages(result, ref.display, linear, r.display, tolerances_,
                                             &ref.options.output, true);
        r.pass = r.figures.within(tolerances_);
        r.heatMap = reference::errorMap(result, ref.display, r.display, &ref.options.output);
        if (r.figures.codeMax > 0 && r.figures.worstX >= 0) {
            r.worst =
                reference::probePixel(ref.scene, ref.options, r.figures.worstX, r.figures.worstY);
            r.learnerCode = codeAt(r.display, r.figures.worstX, r.figures.worstY);
        }
        v.pass = v.pass && r.pass;
        v.cases.push_back(std::move(r));
    }
    if (v.pass) return v;
    for (const Mistake& mistake : exercise_.mistakes) {
        int peak = 0;
        for (std::size_t c = 0; c < cases_.size() && peak <= tolerances_.codeMax; ++c)
            peak = std::max(peak, peakDifference(v.cases[c].display, mistakeImage(mistake, c),
                                                 cases_[c].reference.result));
        if (peak <= tolerances_.codeMax && (!v.mistake || peak < v.mistakeCodes)) {
            v.mistake = &mistake;
            v.mistakeCodes = peak;
        }
    }
    if (!v.mistake) {
        std::size_t worst = 0;
        for (std::size_t c = 1; c < v.cases.size(); ++c)
            if (v.cases[c].figures.codeMax > v.cases[worst].figures.codeMax) worst = c;
        v.hint = hintAt(v.cases[worst], worst);
    }
    return v;
}

// Which of the reference's terms at the worst pixel is nearest the size of the learner's
// difference from it: a pointer to the line to look at, not a proof.
std::string Grader::hintAt(const CaseResult& r, std::size_t c) const {
    const std::string where = "at the worst pixel of the case " + r.spec->name + " (" +
                              std::to_string(r.figures.worstX) + ", " +
                              std::to_string(r.figures.worstY) + ")";
    if (r.figures.nonFinitePixels > 0)
        return reference::describeNonFinite(r.figures) +
               ": a pow of a negative number, a normalize of a zero vector or a division by zero";
    if (!r.worst) return where + " the images differ";
    const reference::PixelProbe& p = *r.worst;
    if (!p.object)
        return where + " the background differs: yours " + codes(r.learnerCode) +
               ", the clear colour " + codes(p.code);
    for (const reference::LightProbe& light : p.lights)
        if (light.cutOff && cases_[c].reference.options.output.view == scene::View::Cutoff)
            return where + " Phong is cut off (N.L > 0, V.R <= 0, N.H > 0 for light " +
                   std::to_string(light.index) + "): yours " + codes(r.learnerCode) + ", magenta " +
                   codes(p.code);
    const scene::Scene& scene = cases_[c].reference.scene;
    const scene::Material& m = scene.objects[std::size_t(*p.object)].material;
    // The channel the learner is furthest off in, in linear light.
    const scene::ResolvedOutput& output = cases_[c].reference.options.output;
    int ch = 0;
    double diff = 0;
    for (int k = 0; k < 3; ++k) {
        const double d = decodeCode(r.learnerCode[std::size_t(k)], output) - p.radiance[k];
        if (std::abs(d) > std::abs(diff)) {
            diff = d;
            ch = k;
        }
    }
    double diffuseSum = 0, specularSum = 0;
    for (const reference::LightProbe& light : p.lights) {
        const double color = scene.lights[std::size_t(light.index)].color[ch];
        diffuseSum += light.attenuation * std::max(light.nDotL, 0.0) * color;
        const double spec =
            m.specular.model == scene::SpecularModel::Phong ? light.phong : light.blinnPhong;
        specularSum += light.attenuation * spec * color;
    }
    double albedo = 0, specularColor = m.specular.color[ch];
    if (m.specular.fromAlbedo) {
        const double sum = m.ambient + diffuseSum + specularSum;
        albedo = sum > 0 ? p.radiance[ch] / sum : 0;
        specularColor = albedo;
    } else {
        const double sum = m.ambient + diffuseSum;
        albedo = sum > 0 ? (p.radiance[ch] - specularColor * specularSum) / sum : 0;
    }
    const std::array<std::pair<const char*, double>, 3> terms = {{
        {"ambient", m.ambient * albedo},
        {"diffuse", albedo * diffuseSum},
        {"specular", specularColor * specularSum},
    }};
    auto nearest = std::min_element(terms.begin(), terms.end(), [&](auto& a, auto& b) {
        return std::abs(std::abs(diff) - a.second) < std::abs(std::abs(diff) - b.second);
    });
    std::string text = where + " yours is " + (diff > 0 ? "brighter" : "darker") + " by " +
                       fixed(std::abs(diff)) + " in linear light (" + "RGB"[ch] +
                       "); the reference's terms there: ";
    for (std::size_t k = 0; k < terms.size(); ++k)
        text += std::string(k ? ", " : "") + terms[k].first + " " + fixed(terms[k].second);
    return text + ": the " + nearest->first + " term is nearest that size; look at it first";
}

std::vector<std::string> Grader::describe(const Verdict& v, const std::string& file) const {
    std::vector<std::string> lines;
    const int tol = tolerances_.codeMax;
    lines.push_back("exercise " + exercise_.name + ", " + file + ": " +
                    std::to_string(v.cases.size()) + " cases at " + std::to_string(options_.width) +
                    "x" + std::to_string(options_.height) + ", each to be within " +
                    std::to_string(tol) + " code of the reference");
    for (const CaseResult& r : v.cases) {
        const reference::ErrorFigures& f = r.figures;
        lines.push_back("  " + r.spec->name + " (" + r.spec->what +
                        "): " + (r.pass ? "pass" : "FAIL") + ", codes mean " +
                        fixed(f.codeMean, 4) + ", peak " + std::to_string(f.codeMax) + ", " +
                        fixed(100 * f.shareOverOneCode, 2) + "% of pixels off by more than " +
                        std::to_string(tol));
        if (f.nonFinitePixels) lines.push_back("    " + reference::describeNonFinite(f));
        if (r.pass || !r.worst) continue;
        const reference::PixelProbe& p = *r.worst;
        lines.push_back("    worst pixel (" + std::to_string(p.x) + ", " + std::to_string(p.y) +
                        "): yours " + codes(r.learnerCode) + ", the reference's " + codes(p.code) +
                        ", radiance " + fixed(p.radiance.x) + " " + fixed(p.radiance.y) + " " +
                        fixed(p.radiance.z));
        const scene::Scene& scene =
            cases_[std::size_t(r.spec - exercise_.cases.data())].reference.scene;
        for (const reference::LightProbe& l : p.lights) {
            const double e = scene.objects[std::size_t(*p.object)].material.specular.shininess;
            lines.push_back("    light " + std::to_string(l.index) + ": N.L " + fixed(l.nDotL) +
                            ", V.R " + fixed(l.vDotR) + ", N.H " + fixed(l.nDotH) + ", Phong " +
                            fixed(l.phong) + ", Blinn-Phong " + fixed(l.blinnPhong) +
                            " at exponent " + fixed(e, 1) + ", attenuation " +
                            fixed(l.attenuation) + (l.cutOff ? ", Phong cut off" : ""));
        }
    }
    if (v.pass)
        lines.push_back("PASS: every case within " + std::to_string(tol) +
                        " code of the reference");
    else if (v.mistake)
        lines.push_back("FAIL: your image matches \"" + v.mistake->label + "\" within " +
                        std::to_string(tol) + " code on every case: " + v.mistake->why);
    else
        lines.push_back("FAIL: it matches none of the known mistakes; " + v.hint);
    return lines;
}

nlohmann::json Grader::json(const Verdict& v, const std::string& file) const {
    nlohmann::json cases = nlohmann::json::array();
    for (const CaseResult& r : v.cases) {
        nlohmann::json c = {{"name", r.spec->name},
                            {"what", r.spec->what},
                            {"pass", r.pass},
                            {"code_max", r.figures.codeMax},
                            {"code_mean", r.figures.codeMean},
                            {"share_over_tolerance", r.figures.shareOverOneCode},
                            {"non_finite_pixels", r.figures.nonFinitePixels}};
        if (r.worst)
            c["worst"] = {{"x", r.worst->x},
                          {"y", r.worst->y},
                          {"yours", r.learnerCode},
                          {"reference", r.worst->code}};
        cases.push_back(std::move(c));
    }
    nlohmann::json j = {{"exercise", exercise_.name},
                        {"file", file},
                        {"width", options_.width},
                        {"height", options_.height},
                        {"code_tolerance", tolerances_.codeMax},
                        {"pass", v.pass},
                        {"cases", std::move(cases)},
                        {"mistake", nullptr},
                        {"hint", v.hint}};
    if (v.mistake)
        j["mistake"] = {{"id", v.mistake->id},
                        {"label", v.mistake->label},
                        {"why", v.mistake->why},
                        {"codes", v.mistakeCodes}};
    return j;
}

image::Image8 Grader::heatMaps(const Verdict& v) const {
    image::Image8 all{.width = options_.width, .height = options_.height * int(v.cases.size())};
    for (const CaseResult& r : v.cases)
        all.rgba.insert(all.rgba.end(), r.heatMap.rgba.begin(), r.heatMap.rgba.end());
    return all;
}

} // namespace halfway::app::exercise
