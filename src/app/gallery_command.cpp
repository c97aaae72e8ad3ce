// `halfway gallery`: the lecture's comparisons rendered as labelled PNG sheets, with index.md.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "app/cli_options.h"
#include "app/commands.h"
#include "app/data_dir.h"
#include "app/gallery_sheet.h"
#include "app/output_paths.h"
#include "base/error.h"
#include "image/image.h"
#include "render/renderer.h"
#include "render/textures.h"
#include "shading.h"

namespace halfway::app {
namespace {

namespace fs = std::filesystem;

constexpr int kTileWidth = 640, kTileHeight = 360;
// The exponent search compares many renders; a quarter of the pixels is plenty for a fit.
constexpr int kMatchWidth = 320, kMatchHeight = 180;
// Golden-section steps: 2 + 12 evaluations narrow log(e) over [p/8, 8p] to 0.618^13 of its
// width, under 1% in the exponent.
constexpr int kSearchRenders = 14;
// The ramp is one texel per pixel column, wide and low so its darkest tenth spans 128 pixels.
constexpr int kRampWidth = 1280, kRampHeight = 160;
constexpr double kDark = 0.1; // "darkest 10%": linear radiance below this

// The scenes of the --scenes folder that the sheets render.
constexpr const char* kAdvancedLighting = "advanced_lighting.json";
constexpr const char* kGammaCorrection = "gamma_correction.json";
constexpr const char* kLinearMaps = "linear_maps.json";

struct GalleryArgs {
    std::string out = "gallery";
    std::string scenes = sceneDirectory().string();
    bool verbose = false;
};

// A private temporary folder (the ramp texture and its scene), removed when the gallery ends.
struct TempFolder {
    fs::path path;
    TempFolder() {
        std::error_code ec;
        path = fs::temp_directory_path(ec) / ("halfway_gallery_" + std::to_string(::getpid()));
        if (ec) throwIo("no temporary folder for the gallery (TMPDIR): " + ec.message());
        fs::remove_all(path, ec);
        if (!fs::create_directories(path, ec))
            throwIo(path.string() +
                    ": cannot create the gallery's temporary folder: " + ec.message());
    }
    ~TempFolder() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    TempFolder(const TempFolder&) = delete;
    TempFolder& operator=(const TempFolder&) = delete;
};

// What every sheet needs: the one device context of the whole gallery, the scene resources
// every tile of a scene shares, and where scenes are.
struct Gallery {
    const vk::Context& context;
    render::SceneResourcesCache& resources;
    fs::path scenes;
    fs::path temp;
};

// A finished sheet: its image and its entry in index.md.
struct Sheet {
    image::Image8 image;
    std::string title, text;
};

struct TileSpec {
    std::string label;
    RenderOptions options; // over the scene file, as `halfway render` applies them
};

Prepared setup(const fs::path& sceneFile, RenderOptions options, int width, int height) {
    options.width = width;
    options.height = height;
    return prepare(sceneFile.string(), options);
}

// The one way the gallery renders: the warm-up frame alone (render(0)) is the image, since
// no timing is wanted.
render::RenderOutput renderTile(const Gallery& g, const Prepared& p, bool readLinear) {
    render::RenderSettings settings{.width = p.width,
                                    .height = p.height,
                                    .output = p.output,
                                    .readDisplay = true,
                                    .readLinear = readLinear,
                                    .shader = p.shader};
    return render::Renderer(g.context, g.resources.resources(p.scene), p.scene, settings).render(0);
}

std::vector<Tile> renderTiles(const Gallery& g, const std::string& scene,
                              const std::vector<TileSpec>& specs) {
    std::vector<Tile> tiles;
    for (const TileSpec& spec : specs)
        tiles.push_back(
            {renderTile(g, setup(g.scenes / scene, spec.options, kTileWidth, kTileHeight), false)
                 .display,
             spec.label});
    return tiles;
}

RenderOptions specular(scene::SpecularModel model, double shininess) {
    RenderOptions o;
    o.specular = model;
    o.shininess = shininess;
    return o;
}

std::string fixed(double value, int digits) {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(digits);
    s << value;
    return s.str();
}

Sheet cutoffSheet(const Gallery& g) {
    std::vector<TileSpec> specs;
    for (double e : {0.5, 1.0})
        for (auto model : {scene::SpecularModel::Phong, scene::SpecularModel::BlinnPhong})
            specs.push_back({std::string(scene::label(model)) + ", exponent " + fixed(e, 1),
                             specular(model, e)});
    for (double e : {0.5, 1.0}) {
        RenderOptions o = specular(scene::SpecularModel::Phong, e);
        o.view = scene::View::Cutoff;
        specs.push_back({"Phong, exponent " + fixed(e, 1) + ", --view cutoff", o});
    }
    return {composeSheet(renderTiles(g, kAdvancedLighting, specs), 2),
            "Phong against Blinn-Phong at low exponents: the cut-off",
            "The advanced_lighting floor (LearnOpenGL 5.1: one white light above a wood floor, "
            "gamma off) with Phong on the left and Blinn-Phong on the right, at exponents 0.5 "
            "(top) and 1.0 (bottom). Phong's highlight ends in a hard edge where the angle "
            "between the view and the reflection vector passes 90 degrees and V.R turns "
            "negative; a low exponent makes the highlight wide enough to reach it. The lecture "
            "shows exactly this break and fixes it with the halfway vector H = normalize(L + V): "
            "for a light and a viewer above the surface N.H stays positive, so Blinn-Phong fades "
            "smoothly to the far edge of the floor. The bottom row is Phong with --view cutoff: "
            "magenta marks every pixel where V.R <= 0 while N.L > 0 and N.H > 0, the region "
            "where Phong's term is cut and Blinn-Phong's is not."};
}

// The rendered radiance's squared distance: the least-squares figure of the exponent search.
double squaredError(const image::ImageF& a, const image::ImageF& b) {
    double sum = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        if (i % 4 != 3) sum += (double(a.rgba[i]) - b.rgba[i]) * (a.rgba[i] - b.rgba[i]);
    return sum;
}

// Where the floor is seen from. The lecture's view grazes the floor (camera and light both 0.5
// above it); its 2-4x rule comes from the near-normal case, where the angle between N and H
// is half that between R and V. Both are measured, because they disagree.
struct View {
    const char* name;
    bool overhead; // false: the scene file's camera and light
};
constexpr View kViews[] = {{"lecture view", false}, {"overhead view", true}};

// A Phong or Blinn-Phong render of the advanced_lighting floor from `view`. `specularOnly`
// drops texture, albedo and ambient so that the radiance is the highlight alone (the floor's
// specular colour is a constant 0.3, so the diffuse term would cancel in the fit anyway; an
// untextured scene makes each of the search's renders cheaper).
Prepared floorRender(const Gallery& g, const View& view, scene::SpecularModel model,
                     double shininess, int width, int height, bool specularOnly) {
    Prepared p = setup(g.scenes / kAdvancedLighting, specular(model, shininess), width, height);
    if (view.overhead) {
        // Looking down at the floor at about 70 degrees, the light above it ahead of the camera:
        // the highlight is seen near the normal.
        p.scene.camera.position = {0, 2.5, 1};
        p.scene.camera.target = {0, -0.5, 0};
        p.scene.camera.up = {0, 0, -1};
        for (auto& light : p.scene.lights)
            light.position = {0, 1.5, -1};
    }
    if (specularOnly)
        for (auto& object : p.scene.objects) {
            object.material.texture.reset();
            object.material.albedo = glm::dvec3(0);
            object.material.ambient = 0;
        }
    return p;
}

// The Blinn-Phong exponent whose highlight is nearest, in least squares over the linear
// radiance, to Phong's at `phong`: golden-section search on log(e) over [p/8, 8p], which holds
// the lecture's 2-4x and its inverse with room to spare.
double matchBlinnExponent(const Gallery& g, const View& view, double phong) {
    auto probe = [&](scene::SpecularModel model, double e) {
        return renderTile(g, floorRender(g, view, model, e, kMatchWidth, kMatchHeight, true), true)
            .linear;
    };
    const image::ImageF target = probe(scene::SpecularModel::Phong, phong);
    double bestError = INFINITY, best = phong;
    auto error = [&](double logE) {
        double e = std::exp(logE);
        double err = squaredError(probe(scene::SpecularModel::BlinnPhong, e), target);
        if (err < bestError) bestError = err, best = e;
        return err;
    };
    const double k = (std::sqrt(5.0) - 1) / 2;
    double a = std::log(phong / 8), b = std::log(8 * phong);
    double c = b - k * (b - a), d = a + k * (b - a);
    double fc = error(c), fd = error(d);
    for (int i = 2; i < kSearchRenders; ++i) {
        if (fc < fd) {
            b = d, d = c, fd = fc;
            c = b - k * (b - a);
            fc = error(c);
        } else {
            a = c, c = d, fc = fd;
            d = a + k * (b - a);
            fd = error(d);
        }
    }
    return best;
}

// Rows of Phong/Blinn-Phong pairs, the lecture's view on the left, overhead on the right: the
// lecture's Phong 8 against Blinn-Phong 32, then each Phong exponent with its best match.
Sheet exponentSheet(const Gallery& g) {
    std::vector<Tile> tiles;
    auto tile = [&](const View& view, scene::SpecularModel model, double e, std::string label) {
        tiles.push_back(
            {renderTile(g, floorRender(g, view, model, e, kTileWidth, kTileHeight, false), false)
                 .display,
             std::move(label)});
    };
    for (const View& view : kViews) {
        tile(view, scene::SpecularModel::Phong, 8, std::string("Phong 8, ") + view.name);
        tile(view, scene::SpecularModel::BlinnPhong, 32, "Blinn-Phong 32 (the lecture's pair)");
    }
    std::string list;
    for (double p : {4.0, 8.0, 16.0, 32.0, 64.0})
        for (const View& view : kViews) {
            double e = matchBlinnExponent(g, view, p);
            std::string ratio = fixed(e / p, 2);
            std::cout << "exponent_match: " << view.name << ": phong " << p << " ~ blinn-phong "
                      << fixed(e, 1) << " (ratio " << ratio << ")" << std::endl;
            list += "- " + std::string(view.name) + ", Phong " + fixed(p, 0) + ": Blinn-Phong " +
                    fixed(e, 1) + ", ratio " + ratio + "\n";
            tile(view, scene::SpecularModel::Phong, p, "Phong " + fixed(p, 0) + ", " + view.name);
            tile(view, scene::SpecularModel::BlinnPhong, e,
                 "Blinn-Phong " + fixed(e, 1) + " = " + ratio + " x Phong " + fixed(p, 0));
        }
    return {composeSheet(tiles, 4), "Matching exponents: the 2-4x rule and where it fails",
            "Phong/Blinn-Phong pairs on the advanced_lighting floor, two pairs a row: on the left "
            "from the lecture's camera (the floor seen at a grazing angle, the light 0.5 above "
            "it), on the right from above (camera at (0, 2.5, 1) looking down, light at "
            "(0, 1.5, -1)). The top row is the lecture's Phong 8 against Blinn-Phong 32; each "
            "further row is a Phong exponent with the Blinn-Phong exponent whose highlight "
            "matches best: a least-squares fit over the rendered linear radiance at " +
                std::to_string(kMatchWidth) + "x" + std::to_string(kMatchHeight) +
                ", specular only (texture, albedo and ambient removed; the floor's specular "
                "colour is constant, so the diffuse term would cancel anyway), by golden-section "
                "search on log(e) over [p/8, 8p] in " +
                std::to_string(kSearchRenders) +
                " renders. The lecture's rule of thumb is an exponent 2 to 4 times Phong's, "
                "because near the normal the angle between N and H is half that between R and V "
                "(cos(t/2)^4p ~ cos(t)^p): the overhead view agrees, at about 4. At the lecture's "
                "own grazing view it does not: there L + V is short, so a sideways step of the "
                "view tilts H far more than it turns V from R, and Blinn-Phong's highlight is a "
                "narrow streak stretched towards the camera (as the lecture's own pictures "
                "show) that no higher exponent makes resemble Phong's round one; the least-squares "
                "match is then a lower exponent than Phong's. Measured:\n\n" +
                list};
}

Sheet attenuationSheet(const Gallery& g) {
    using scene::Attenuation, scene::GammaMode;
    auto options = [](GammaMode gamma, Attenuation attenuation) {
        RenderOptions o;
        o.gamma = gamma;
        o.attenuation = attenuation;
        // LearnOpenGL's uncorrected image samples the wood as it is stored; its corrected one
        // decodes it (the scene file asks for hardware decoding, which `off` must not keep).
        o.textureDecode =
            gamma == GammaMode::Off ? scene::TextureDecode::None : scene::TextureDecode::Hardware;
        return o;
    };
    std::vector<TileSpec> specs = {
        {"gamma off, 1/d (texture not decoded)", options(GammaMode::Off, Attenuation::Inverse)},
        {"gamma off, 1/d^2 (texture not decoded)",
         options(GammaMode::Off, Attenuation::InverseSquare)},
        {"gamma srgb, 1/d", options(GammaMode::Srgb, Attenuation::Inverse)},
        {"gamma srgb, 1/d^2", options(GammaMode::Srgb, Attenuation::InverseSquare)}};
    return {composeSheet(renderTiles(g, kGammaCorrection, specs), 2),
            "Attenuation with and without gamma correction",
            "The gamma_correction scene (LearnOpenGL 5.2: four lights of grey 0.25, 0.5, 0.75 "
            "and 1.0 from left to right over the wood floor): the top row encodes nothing (gamma "
            "off, the texture sampled as stored), the bottom row writes to an sRGB framebuffer "
            "(texture decoded by the hardware); the left column falls off as 1/d, the right as "
            "1/d^2. Without correction the monitor's curve darkens every value again, so the "
            "physically right 1/d^2 looks far too steep and 1/d looks plausible; that is why the "
            "lecture pairs 1/d with gamma off. With gamma correction the light is shown as "
            "computed: 1/d^2 gives the natural fall-off and 1/d looks too bright and flat."};
}

Sheet textureSheet(const Gallery& g) {
    using scene::TextureDecode;
    auto decode = [](TextureDecode how) {
        RenderOptions o;
        o.gamma = scene::GammaMode::Srgb;
        o.textureDecode = how;
        return o;
    };
    std::vector<TileSpec> specs = {
        {"texture decode: hardware (sRGB image)", decode(TextureDecode::Hardware)},
        {"texture decode: shader (pow 2.2)", decode(TextureDecode::Shader)},
        {"texture decode: none", decode(TextureDecode::None)},
        {"texture decode: twice (sampler, then pow 2.2)", decode(TextureDecode::Twice)}};
    return {composeSheet(renderTiles(g, kGammaCorrection, specs), 2), "Decoding the sRGB texture",
            "The gamma_correction scene with an sRGB framebuffer and the sRGB wood texture "
            "decoded four ways: by the hardware (an R8G8B8A8_SRGB image, decoded per texel "
            "before filtering), in the shader (the filtered value raised to 2.2), not at all, "
            "and twice (the lecture's mistake: an sRGB image whose decoded value the shader "
            "raises to 2.2 again, far too dark). "
            "The lecture: textures are authored in sRGB space, so a gamma-corrected pipeline "
            "must bring them to linear first (GL_SRGB internal formats, or pow 2.2 in the "
            "shader); otherwise the encode is applied twice and the floor comes out washed "
            "out and too bright, as in the third tile. The two decodes agree closely: 2.2 is "
            "near the sRGB curve except in the darkest codes."};
}

Sheet encodeTwiceSheet(const Gallery& g) {
    auto mode = [](scene::GammaMode gamma) {
        RenderOptions o;
        o.gamma = gamma;
        return o;
    };
    std::vector<TileSpec> specs = {
        {"encoded once: sRGB framebuffer", mode(scene::GammaMode::Srgb)},
        {"encoded twice: shader sRGB, then an sRGB framebuffer", mode(scene::GammaMode::Twice)}};
    return {composeSheet(renderTiles(g, kGammaCorrection, specs), 2),
            "The output encoded once or twice",
            "The gamma_correction scene encoded once, by an sRGB framebuffer, and twice: the "
            "fragment shader applies the sRGB curve and the sRGB framebuffer applies it again "
            "(--gamma twice). The lecture warns of exactly this: with an sRGB framebuffer the "
            "shader must not encode too, or every dark and middle tone is lifted and the image "
            "is washed out, as on the right."};
}

Sheet displaySheet(const Gallery& g) {
    using scene::Transfer;
    auto curve = [](Transfer transfer, double value) {
        RenderOptions o;
        o.gamma = scene::GammaMode::Shader;
        o.transfer = transfer;
        o.gammaValue = value;
        return o;
    };
    std::vector<TileSpec> specs = {{"shader, power G = 1.0", curve(Transfer::Power, 1.0)},
                                   {"shader, power G = 2.2", curve(Transfer::Power, 2.2)},
                                   {"shader, power G = 2.8", curve(Transfer::Power, 2.8)},
                                   {"shader, exact sRGB", curve(Transfer::Srgb, 2.2)}};
    return {composeSheet(renderTiles(g, kGammaCorrection, specs), 2), "Output curves",
            "The gamma_correction scene encoded in the fragment shader with x^(1/G) for G = "
            "1.0, 2.2 and 2.8, and with the exact sRGB curve. G = 1 encodes nothing: the "
            "monitor's gamma darkens the image as with gamma off. The lecture's "
            "pow(color, 1/2.2) is nearly the sRGB curve (it differs only in the darkest tones, "
            "where sRGB is a straight line), while G = 2.8 over-corrects for a 2.2 display and "
            "lifts the dark and middle tones into a grey, washed-out image. The lecture notes "
            "that a shader encode must come once, at the very end, and that an sRGB "
            "framebuffer does the same for you."};
}

// What decoding a map as sRGB does to it, over its texels: the mean angle between each normal
// read as stored and the same texel decoded first, and the share of the specular map's mean
// that the decode takes away. A float map is not decoded (docs/scene-format.md).
struct MapDecodeEffect {
    double meanTiltDegrees = 0;
    double specularLost = 0;
};

MapDecodeEffect mapDecodeEffect(const scene::Material& material) {
    auto texels = [](const scene::Texture& texture, auto&& visit) {
        const image::TextureData data = render::loadTextureData(texture);
        const std::size_t n = std::size_t(data.width) * data.height;
        for (std::size_t i = 0; i < n; ++i) {
            glm::dvec3 stored(0), decoded(0);
            for (int c = 0; c < 3; ++c) {
                stored[c] = data.isFloat() ? data.rgbaF[4 * i + c] : data.rgba8[4 * i + c] / 255.0;
                decoded[c] = data.isFloat() ? stored[c] : shading::srgbDecode(stored[c]);
            }
            visit(stored, decoded);
        }
        return n;
    };
    MapDecodeEffect effect;
    if (material.normalMap) {
        double sum = 0;
        const std::size_t n = texels(*material.normalMap, [&](glm::dvec3 a, glm::dvec3 b) {
            const double c = glm::dot(shading::mappedNormal(a, material.normalStrength),
                                      shading::mappedNormal(b, material.normalStrength));
            sum += std::acos(std::clamp(c, -1.0, 1.0));
        });
        effect.meanTiltDegrees = sum / double(std::max<std::size_t>(n, 1)) * 180 / std::numbers::pi;
    }
    if (material.specularMap) {
        double stored = 0, decoded = 0;
        texels(*material.specularMap, [&](glm::dvec3 a, glm::dvec3 b) {
            stored += a.x + a.y + a.z;
            decoded += b.x + b.y + b.z;
        });
        effect.specularLost = stored > 0 ? 1 - decoded / stored : 0;
    }
    return effect;
}

// The mean code difference of two images of one size, over the colour channels.
double meanCodeDifference(const image::Image8& a, const image::Image8& b) {
    double sum = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        if (i % 4 != 3) sum += std::abs(int(a.rgba[i]) - int(b.rgba[i]));
    return sum / (double(a.rgba.size()) * 3 / 4);
}

Sheet linearMapsSheet(const Gallery& g) {
    using scene::MapDecode, scene::SpecularModel;
    struct Column {
        SpecularModel model;
        double shininess;
    };
    // Phong at a quarter of Blinn-Phong's exponent: the lecture's 4x rule, seen from above.
    const Column columns[] = {{SpecularModel::Phong, 16}, {SpecularModel::BlinnPhong, 64}};
    std::vector<TileSpec> specs;
    for (MapDecode decode : {MapDecode::Linear, MapDecode::Srgb})
        for (const Column& c : columns) {
            RenderOptions o = specular(c.model, c.shininess);
            o.mapDecode = decode;
            specs.push_back({std::string(scene::label(c.model)) + " " + fixed(c.shininess, 0) +
                                 ", maps " + std::string(scene::name(decode)) +
                                 (decode == MapDecode::Linear ? " (right)" : " (wrong)"),
                             o});
        }
    std::vector<Tile> tiles = renderTiles(g, kLinearMaps, specs);
    const MapDecodeEffect effect =
        mapDecodeEffect(scene::loadScene(g.scenes / kLinearMaps).objects.at(0).material);
    std::string list;
    for (std::size_t c = 0; c < 2; ++c) {
        const double d = meanCodeDifference(tiles[c].image, tiles[c + 2].image);
        list += "- " + std::string(scene::label(columns[c].model)) +
                ": the sRGB-decoded tile differs from the linear one by " + fixed(d, 2) +
                " codes on average\n";
    }
    std::cout << "linear_maps: normals tilted " << fixed(effect.meanTiltDegrees, 2)
              << " degrees on average, specular map " << fixed(100 * effect.specularLost, 1)
              << "% lower" << std::endl;
    return {composeSheet(tiles, 2), "Linear maps: normal and specular maps decoded as sRGB",
            "The gamma_correction floor with the wood's normal map (the planks' gaps as grooves, "
            "the growth rings as a faint relief) and specular map (gaps and knots rough, boards "
            "glossier), Phong 16 on the left and Blinn-Phong 64 on the right, an sRGB "
            "framebuffer and the diffuse texture decoded by the hardware. The top row reads "
            "both maps as stored (--map-decode linear), the bottom row runs them through the "
            "sRGB curve first (--map-decode srgb), as an sRGB image format would. The lecture's "
            "last rule of its sRGB part: the texture that colours a surface is authored in "
            "sRGB, but the textures that light it hold data, not colour, and must not be "
            "decoded. Decoded, the normal map's 2c - 1 is pulled towards -1: every normal "
            "leans towards -x and -y and the bumps flatten and tilt (on average " +
                fixed(effect.meanTiltDegrees, 1) +
                " degrees from the right normal, over the map's texels), and the specular map's "
                "mid-greys darken (" +
                fixed(100 * effect.specularLost, 0) +
                "% less specular on average), so the highlights dim and shift. Measured:\n\n" +
                list};
}

// A linear 0 -> 1 ramp seen head-on on an unlit quad with ambient 1 and nearest filtering, so
// every pixel's radiance is a ramp texel exactly: whatever banding shows is the encoding's.
fs::path writeRampScene(const Gallery& g) {
    image::ImageF ramp{.width = kRampWidth, .height = 1};
    ramp.rgba.resize(std::size_t(kRampWidth) * 4);
    for (int i = 0; i < kRampWidth; ++i)
        for (int c = 0; c < 4; ++c)
            ramp.rgba[std::size_t(i) * 4 + c] = c == 3 ? 1.f : float(i) / (kRampWidth - 1);
    image::writeExr(g.temp / "ramp.exr", ramp);
    // The quad just fills the 45-degree view at distance 1 (0.1% over, so no edge pixel
    // misses it).
    const double halfHeight = std::tan(22.5 * std::numbers::pi / 180) * 1.001;
    const double aspect = double(kRampWidth) / kRampHeight;
    std::ofstream scene(g.temp / "ramp.json");
    scene << R"({"camera": {"position": [0, 0, 1], "target": [0, 0, 0], "fov_y": 45},)"
          << R"( "lights": [], "objects": [{"type": "quad", "center": [0, 0, 0],)"
          << R"( "normal": [0, 0, 1], "tangent": [1, 0, 0], "size": [)"
          << fixed(2 * halfHeight * aspect, 6) << ", " << fixed(2 * halfHeight, 6) << "],"
          << R"( "material": {"ambient": 1, "texture": {"file": "ramp.exr", "encoding": "linear",)"
          << R"( "filter": "nearest", "mipmaps": false}}}]})";
    scene.close();
    if (!scene) throwIo((g.temp / "ramp.json").string() + ": cannot write the ramp scene");
    return g.temp / "ramp.json";
}

// Distinct display codes (red; the ramp is grey) among the pixels whose radiance is below kDark.
int darkCodes(const render::RenderOutput& out) {
    std::set<std::uint8_t> codes;
    for (std::size_t i = 0; i < out.linear.rgba.size(); i += 4)
        if (out.linear.rgba[i] < kDark) codes.insert(out.display.rgba[i]);
    return int(codes.size());
}

Sheet bandingSheet(const Gallery& g) {
    fs::path scene = writeRampScene(g);
    using scene::GammaMode, scene::Intermediate, scene::Transfer;
    auto mode = [](GammaMode gamma, Intermediate intermediate, Transfer transfer) {
        RenderOptions o;
        o.gamma = gamma;
        o.intermediate = intermediate;
        o.transfer = transfer;
        return o;
    };
    std::vector<TileSpec> specs = {
        {"off", mode(GammaMode::Off, Intermediate::Rgba16f, Transfer::Srgb)},
        {"srgb framebuffer", mode(GammaMode::Srgb, Intermediate::Rgba16f, Transfer::Srgb)},
        {"shader, power 2.2", mode(GammaMode::Shader, Intermediate::Rgba16f, Transfer::Power)},
        {"compute, sRGB from rgba16f",
         mode(GammaMode::Compute, Intermediate::Rgba16f, Transfer::Srgb)},
        {"compute, sRGB from rgba8",
         mode(GammaMode::Compute, Intermediate::Rgba8, Transfer::Srgb)}};
    std::vector<Tile> tiles;
    std::string list;
    for (const TileSpec& spec : specs) {
        render::RenderOutput out =
            renderTile(g, setup(scene, spec.options, kRampWidth, kRampHeight), true);
        int codes = darkCodes(out);
        std::cout << "banding: " << spec.label << ": " << codes << " codes below linear " << kDark
                  << std::endl;
        list += "- " + spec.label + ": " + std::to_string(codes) + " codes\n";
        tiles.push_back(
            {std::move(out.display), spec.label + ": " + std::to_string(codes) + " dark codes"});
    }
    return {composeSheet(tiles, 1), "Banding: where the 8-bit codes go",
            "A linear ramp from 0 (left) to 1 (right), one texel per pixel column, on an unlit "
            "quad with ambient 1 and nearest filtering, so the radiance is the ramp exactly. "
            "Each tile counts the distinct output codes among the pixels below linear radiance "
            "0.1 (the darkest tenth, 128 pixel columns). Storing linear values in 8 bits (`off`, "
            "and `compute` from an rgba8 intermediate) leaves only about 26 codes for that "
            "tenth, and the darks band; an encode from full precision (the sRGB framebuffer, "
            "the shader's power 2.2, `compute` from rgba16f) maps it onto codes 0 to 89, a "
            "third of the range, of which the 128 columns reach most. That is the lecture's reason "
            "for gamma: our eyes are more sensitive to "
            "changes in dark tones, and the sRGB curve gives them the precision. Measured:\n\n" +
                list};
}

int runGallery(const GalleryArgs& args) {
    const fs::path out = args.out;
    struct Entry {
        const char* name;
        Sheet (*make)(const Gallery&);
    };
    const std::array<Entry, 8> entries = {{{"phong_vs_blinn_cutoff", cutoffSheet},
                                           {"exponent_match", exponentSheet},
                                           {"attenuation_gamma", attenuationSheet},
                                           {"texture_decode", textureSheet},
                                           {"encode_twice", encodeTwiceSheet},
                                           {"display_curves", displaySheet},
                                           {"banding", bandingSheet},
                                           {"linear_maps", linearMapsSheet}}};
    checkOutputFolder("--out", out);
    std::vector<NamedFile> inputs, outputs;
    for (const char* name : {kAdvancedLighting, kGammaCorrection, kLinearMaps})
        for (NamedFile& file : sceneInputs(scene::loadScene(fs::path(args.scenes) / name)))
            inputs.push_back(std::move(file));
    for (const Entry& entry : entries)
        outputs.push_back({"--out", out / (std::string(entry.name) + ".png")});
    outputs.push_back({"--out", out / "index.md"});
    checkOutputs(inputs, outputs);

    std::error_code ec;
    fs::create_directories(out, ec);
    if (!fs::is_directory(out, ec)) throwIo(out.string() + ": cannot create the gallery folder");
    vk::Context context = openDevice(std::string(), {}); // the sheets' tiles are small
    TempFolder temp;
    // --verbose: a line per texture uploaded and pipeline compiled, over the whole gallery.
    render::SceneResourcesCache resources(context, [&](const std::string& line) {
        if (args.verbose) std::fprintf(stderr, "halfway: gallery: %s\n", line.c_str());
    });
    const Gallery gallery{context, resources, args.scenes, temp.path};

    std::string index = "# halfway gallery\n\nThe comparisons of LearnOpenGL's \"Advanced "
                        "Lighting\" and \"Gamma Correction\" chapters, rendered by halfway. "
                        "Regenerate with `halfway gallery --out DIR`.\n";
    for (std::size_t i = 0; i < entries.size(); ++i) {
        std::string file = std::string(entries[i].name) + ".png";
        std::fprintf(stderr, "halfway: gallery: %zu/%zu %s ...\n", i + 1, entries.size(),
                     entries[i].name);
        Sheet sheet = entries[i].make(gallery);
        image::writePng(out / file, sheet.image);
        index += "\n## " + std::string(1, char('a' + i)) + ". " + sheet.title + "\n\n![" +
                 sheet.title + "](" + file + ")\n\n`" + file + "`: " + sheet.text + "\n";
    }
    image::writeFile(out / "index.md", index);
    return validationExit(context);
}

} // namespace

void addGalleryCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<GalleryArgs>();
    CLI::App* command =
        app.add_subcommand("gallery", "Render the lecture's comparisons as labelled PNG sheets");
    command->add_option("--out", args->out, "Folder of the sheets and index.md [gallery]");
    command->add_option("--scenes", args->scenes, "Folder of the lecture's scenes");
    command->add_flag("--verbose", args->verbose,
                      "List on stderr each texture uploaded and pipeline compiled");
    command->callback([args, &action] { action = [args] { return runGallery(*args); }; });
}

} // namespace halfway::app
