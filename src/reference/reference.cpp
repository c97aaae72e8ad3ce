// The CPU reference renderer: every pixel and encoding of docs/shading.md, in double.
#include "reference/reference.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/memory.h"
#include "base/parallel.h"
#include "reference/visibility_margin.h"
#include "shading.h"
#include "shading/shading_constants.h"

namespace halfway::reference {
namespace {

using glm::dvec2;
using glm::dvec3;

// Texel index of coordinate x (in texels) under wrap mode repeat.
int wrap(double x, int size) {
    auto k = static_cast<long long>(std::floor(x)) % size;
    return static_cast<int>(k < 0 ? k + size : k);
}

// A texture as the device's sampler sees it: no mipmaps, wrap repeat, the --texture-decode of
// docs/shading.md.
struct Sampler {
    const image::TextureData* data = nullptr;
    bool nearest = false;
    const std::array<double, 256>* decodeTable = nullptr; // hardware: decode texels, then filter
    bool powAfterFilter = false;                          // shader: filter, then x^2.2
    double subTexelSteps = 0;   // 2^subTexelBits: bilinear weights on that grid; 0 exact
    double filteredQuantum = 0; // envelope: ± this on the filtered value of UNORM 8-bit texels
};

dvec3 texel(const Sampler& sampler, int x, int y) {
    const image::TextureData& data = *sampler.data;
    std::size_t i = 4 * (static_cast<std::size_t>(y) * data.width + x);
    if (data.isFloat()) return {data.rgbaF[i], data.rgbaF[i + 1], data.rgbaF[i + 2]};
    const std::uint8_t* code = &data.rgba8[i];
    if (sampler.decodeTable) {
        const auto& table = *sampler.decodeTable;
        return {table[code[0]], table[code[1]], table[code[2]]};
    }
    return dvec3(code[0], code[1], code[2]) / 255.0;
}

// Vulkan's texel conventions: texel x covers [x, x+1)/width, its centre is (x+0.5)/width,
// and v = 0 is row 0 of the data.
// `widen` is added to the filtered value before any decode: the envelope's allowance for a
// device that filters 8-bit UNORM texels in 8-bit fixed point.
dvec3 sample(const Sampler& sampler, dvec2 uv, double widen = 0) {
    const int w = sampler.data->width, h = sampler.data->height;
    const double x = uv.x * w, y = uv.y * h;
    dvec3 value;
    if (sampler.nearest) {
        value = texel(sampler, wrap(x, w), wrap(y, h));
    } else {
        const double x0 = std::floor(x - 0.5), y0 = std::floor(y - 0.5);
        double alpha = x - 0.5 - x0, beta = y - 0.5 - y0;
        if (sampler.subTexelSteps > 0) {
            // A weight rounded to 1 moves the sample onto the next texel, as on a device.
            alpha = std::round(alpha * sampler.subTexelSteps) / sampler.subTexelSteps;
            beta = std::round(beta * sampler.subTexelSteps) / sampler.subTexelSteps;
        }
        const int xa = wrap(x0, w), xb = wrap(x0 + 1, w);
        const int ya = wrap(y0, h), yb = wrap(y0 + 1, h);
        value =
            (1 - beta) * ((1 - alpha) * texel(sampler, xa, ya) + alpha * texel(sampler, xb, ya)) +
            beta * ((1 - alpha) * texel(sampler, xa, yb) + alpha * texel(sampler, xb, yb));
    }
    value = glm::max(value + widen, dvec3(0));
    if (sampler.powAfterFilter) value = glm::pow(value, dvec3(shading::kShaderDecodeGamma));
    return value;
}

// Textures loaded once per render; map nodes keep their address, so samplers may point in.
class TextureCache {
  public:
    // A normal map's float texels are kept as the device stores them (image::storedNormalMap).
    const image::TextureData& get(const scene::Texture& texture, bool normalMap = false) {
        const bool builtin = !texture.builtin.empty();
        const std::string key =
            (builtin ? "builtin:" + texture.builtin : "file:" + texture.file.string()) +
            (normalMap ? " as normal map" : "");
        auto it = textures_.find(key);
        if (it == textures_.end()) {
            image::TextureData data =
                builtin ? image::builtinTexture(texture.builtin) : image::loadTexture(texture.file);
            if (normalMap) data = image::storedNormalMap(std::move(data));
            it = textures_.emplace(key, std::move(data)).first;
        }
        return it->second;
    }

  private:
    std::map<std::string, image::TextureData> textures_;
};

// A texture's filter and the device's sub-texel rounding, before any decode.
Sampler filterOf(const scene::Texture& texture, const image::TextureData& data,
                 const Options& options) {
    return {.data = &data,
            .nearest = texture.filter == scene::TextureFilter::Nearest,
            .subTexelSteps =
                options.subTexelBits > 0 ? std::ldexp(1.0, options.subTexelBits) : 0.0};
}

Sampler makeSampler(const scene::Texture& texture, const image::TextureData& data,
                    const Options& options) {
    Sampler sampler = filterOf(texture, data, options);
    const bool srgb8 = !data.isFloat() && texture.encoding == scene::TextureEncoding::Srgb;
    // An approximate decode is judged against what it approximates (after-filter: hardware).
    const scene::TextureDecode decode = shading::targetTextureDecode(options.output.textureDecode);
    // The sampler decodes where the image is read through an sRGB view (hardware, twice); the
    // shader raises the filtered value to 2.2 where its texture mode says so (shader, twice).
    if (srgb8 && scene::implies(decode).srgbView) sampler.decodeTable = &options.srgbDecode;
    if (srgb8 && scene::constant(decode) == shading::kTextureShaderDecode)
        sampler.powAfterFilter = true;
    if (!data.isFloat() && !sampler.decodeTable)
        sampler.filteredQuantum = options.filteredUnormSlack;
    return sampler;
}

// A specular or normal map as the device's sampler sees it: through an sRGB view (the device's
// decode table) where it is decoded as sRGB, else as stored, with the UNORM filtering slack
// where it is filtered.
Sampler makeMapSampler(const scene::Texture& map, const image::TextureData& data,
                       const Options& options) {
    Sampler sampler = filterOf(map, data, options);
    if (!data.isFloat() && scene::decodesAsSrgb(map, options.output))
        sampler.decodeTable = &options.srgbDecode;
    // A nearest sample is a texel as stored; only a filtered one may be a code off.
    if (!data.isFloat() && !sampler.decodeTable && !sampler.nearest)
        sampler.filteredQuantum = options.filteredUnormSlack;
    return sampler;
}

struct Light {
    dvec3 position; // camera-relative
    dvec3 color;
};

// A quad in camera-relative coordinates, with what shading its pixels needs.
struct Object {
    const scene::Quad* quad = nullptr;
    dvec3 center, normal, tangent, bitangent;
    bool frontFacing = false;
    bool cutOff = false;              // Phong with shininess < 1: V·R's sign is an edge
    std::vector<double> lightHeights; // n·(light − centre) per light
    std::optional<Sampler> sampler;
    std::optional<Sampler> normalMap, specularMap; // with --maps on only
    bool mapped() const { return normalMap || specularMap; }
};

// The shading normal of a hit and whether it is a normal map's (lightFactors or
// mappedLightFactors).
struct Normal {
    dvec3 n;
    bool mapped = false;
};

// Bits of the per-pixel V·R sign mask, one per light.
constexpr std::size_t kSignBits = 64;
static_assert(scene::kMaxLights <= kSignBits);

struct Hit {
    int object = -1;
    dvec3 point; // camera-relative
    double a = 0, b = 0;
};

class Tracer {
  public:
    Tracer(const scene::Scene& scene, const Options& options)
        : scene_(scene), view_(shading::viewConstant(options.output.view)) {
        const dvec3 origin = scene.camera.position;
        for (const scene::Light& light : scene.lights)
            lights_.push_back({light.position - origin, light.color});
        objects_.reserve(scene.objects.size());
        for (const scene::Quad& quad : scene.objects) {
            Object& o = objects_.emplace_back();
            o.quad = &quad;
            o.center = quad.center - origin;
            o.normal = quad.normal;
            o.tangent = quad.tangent;
            o.bitangent = glm::cross(quad.normal, quad.tangent);
            // One-sided and planar: the sign of n·(camera − P) is that of n·(camera − centre).
            o.frontFacing = glm::dot(o.normal, -o.center) > 0;
            const scene::Specular& specular = quad.material.specular;
            // The cut-off view's mask flips where V·R changes sign, as Phong's term does below 1.
            o.cutOff = (specular.model == scene::SpecularModel::Phong && specular.shininess < 1) ||
                       view_ == shading::kViewCutoff;
            for (const Light& light : lights_)
                o.lightHeights.push_back(glm::dot(o.normal, light.position - o.center));
            if (quad.material.texture) {
                const scene::Texture& texture = *quad.material.texture;
                o.sampler = makeSampler(texture, textures_.get(texture), options);
            }
            if (options.output.maps == scene::Maps::On) {
                if (const auto& map = quad.material.normalMap)
                    o.normalMap = makeMapSampler(*map, textures_.get(*map, true), options);
                if (const auto& map = quad.material.specularMap)
                    o.specularMap = makeMapSampler(*map, textures_.get(*map), options);
            }
        }
    }

    // The texture coordinate of a hit (docs/scene-format.md, "Quads").
    dvec2 uvOf(const Hit& hit) const {
        const scene::Quad& quad = *objects_[hit.object].quad;
        const dvec2 size = quad.size, repeat = quad.uvRepeat;
        return {(hit.a / size.x + 0.5) * repeat.x, (hit.b / size.y + 0.5) * repeat.y};
    }

    // The world normal of a normal map's filtered texel: shading.h's mappedNormal in the quad's
    // frame (tangent, normal × tangent, normal), turned into world axes.
    Normal mappedNormalOf(const Object& o, dvec3 texel) const {
        const dvec3 m = shading::mappedNormal(texel, o.quad->material.normalStrength);
        return {m.x * o.tangent + m.y * o.bitangent + m.z * o.normal, true};
    }

    // The shading normal at texture coordinate uv: the quad's, or its normal map's.
    Normal normalAt(const Object& o, dvec2 uv) const {
        if (!o.normalMap) return {o.normal, false};
        return mappedNormalOf(o, sample(*o.normalMap, uv));
    }

    // What the maps give at a hit: the normal map's filtered texel and the normal it makes, and
    // the specular map's factor (each absent without its map).
    struct MapValues {
        std::optional<dvec3> normalTexel;
        dvec3 normal{0};
        std::optional<dvec3> specularFactor;
    };
    MapValues mapValues(const Hit& hit) const {
        const Object& o = objects_[hit.object];
        const dvec2 uv = uvOf(hit);
        MapValues values;
        values.normal = o.normal;
        if (o.normalMap) {
            values.normalTexel = sample(*o.normalMap, uv);
            values.normal = mappedNormalOf(o, *values.normalTexel).n;
        }
        if (o.specularMap) values.specularFactor = sample(*o.specularMap, uv);
        return values;
    }

    // The nearest front-facing hit with view depth in [near, far]; ties keep the lower index.
    Hit trace(dvec3 dir) const {
        Hit best;
        double bestDepth = INFINITY;
        for (std::size_t k = 0; k < objects_.size(); ++k) {
            const Object& o = objects_[k];
            const double facing = glm::dot(o.normal, dir);
            if (!o.frontFacing || !(facing < 0)) continue;
            // dir·f = 1, so the ray parameter is the view depth.
            const double depth = glm::dot(o.normal, o.center) / facing;
            if (depth < scene_.camera.near || depth > scene_.camera.far || depth >= bestDepth)
                continue;
            const dvec3 point = depth * dir;
            const dvec3 local = point - o.center;
            const double a = glm::dot(local, o.tangent), b = glm::dot(local, o.bitangent);
            const dvec2 half = o.quad->size / 2.0;
            if (std::abs(a) > half.x || std::abs(b) > half.y) continue;
            best = {static_cast<int>(k), point, a, b};
            bestDepth = depth;
        }
        return best;
    }

    struct Shaded {
        dvec3 radiance, low, high;
    };

    // Radiance at a hit, and its per-channel range over the texture sample positions offset by
    // {−s, 0, +s}² texels, s = slackTexels (low = high = radiance without texture or slack).
    Shaded shade(const Hit& hit, double slackTexels) const {
        const Object& o = objects_[hit.object];
        const dvec3 base = o.quad->material.albedo;
        if (o.mapped()) return shadeMapped(hit, slackTexels);
        if (!o.sampler) {
            const dvec3 r = radiance(hit, base);
            return {r, r, r};
        }
        const dvec2 size = o.quad->size, repeat = o.quad->uvRepeat;
        const dvec2 uv{(hit.a / size.x + 0.5) * repeat.x, (hit.b / size.y + 0.5) * repeat.y};
        const dvec3 albedo = base * sample(*o.sampler, uv);
        const Normal n{o.normal, false};
        const LightSums sums = lightSums(hit, n); // the same for every albedo below
        const dvec3 r = radiance(hit, albedo, dvec3(1), n, sums);
        if (!(slackTexels > 0)) return {r, r, r};
        const dvec2 step =
            slackTexels / dvec2(o.sampler->data->width, o.sampler->data->height); // in uv
        dvec3 low = albedo, high = albedo;
        const double q = o.sampler->filteredQuantum;
        for (int j = -1; j <= 1; ++j) {
            for (int i = -1; i <= 1; ++i) {
                const dvec2 at = uv + dvec2(i, j) * step;
                low = glm::min(low, base * sample(*o.sampler, at, -q));
                high = glm::max(high, base * sample(*o.sampler, at, q));
            }
        }
        // For a fixed hit, channel c of the radiance is k·albedo[c] + m with k ≥ 0: ambient,
        // N·L, attenuation, the specular factor and the light colours are all non-negative,
        // and a specular colour "albedo" only adds such a term. So the extreme albedos give
        // the extreme radiances, and shading those two is the envelope over all nine.
        return {r, radiance(hit, low, dvec3(1), n, sums), radiance(hit, high, dvec3(1), n, sums)};
    }

    // A hit of an object with maps: its radiance and, with slack, its range over the sample
    // positions offset by {−s, 0, +s}² texels (of each texture) and over the filtered values of
    // 8-bit UNORM texels ± their quantum. The radiance is not monotone in the normal, so every
    // position is shaded with each corner of its normal's box; it is monotone in the albedo and
    // the specular factor (non-negative multipliers), whose extremes serve every normal.
    Shaded shadeMapped(const Hit& hit, double slackTexels) const {
        const Object& o = objects_[hit.object];
        const dvec3 base = o.quad->material.albedo;
        const dvec2 uv = uvOf(hit);
        auto albedoAt = [&](dvec2 at, double widen) {
            return o.sampler ? base * sample(*o.sampler, at, widen) : base;
        };
        auto specularAt = [&](dvec2 at, double widen) {
            return o.specularMap ? sample(*o.specularMap, at, widen) : dvec3(1);
        };
        const dvec3 r = radiance(hit, albedoAt(uv, 0), specularAt(uv, 0), normalAt(o, uv));
        if (!(slackTexels > 0)) return {r, r, r};
        auto step = [&](const std::optional<Sampler>& s) {
            return s ? slackTexels / dvec2(s->data->width, s->data->height) : dvec2(0);
        };
        const dvec2 albedoStep = step(o.sampler), normalStep = step(o.normalMap),
                    specularStep = step(o.specularMap);
        const double qa = o.sampler ? o.sampler->filteredQuantum : 0;
        const double qs = o.specularMap ? o.specularMap->filteredQuantum : 0;
        const double qn = o.normalMap ? o.normalMap->filteredQuantum : 0;
        dvec3 low = r, high = r;
        for (int j = -1; j <= 1; ++j) {
            for (int i = -1; i <= 1; ++i) {
                const dvec2 offset(i, j);
                const dvec3 albedoLow = albedoAt(uv + offset * albedoStep, -qa);
                const dvec3 albedoHigh = albedoAt(uv + offset * albedoStep, qa);
                const dvec3 specularLow = specularAt(uv + offset * specularStep, -qs);
                const dvec3 specularHigh = specularAt(uv + offset * specularStep, qs);
                std::vector<Normal> normals;
                if (!o.normalMap) {
                    normals.push_back({o.normal, false});
                } else {
                    const dvec3 texel = sample(*o.normalMap, uv + offset * normalStep);
                    for (int corner = 0; corner < (qn > 0 ? 8 : 1); ++corner) {
                        dvec3 t = texel;
                        for (int c = 0; c < 3; ++c)
                            if (qn > 0) t[c] += (corner >> c & 1) ? qn : -qn;
                        normals.push_back(mappedNormalOf(o, glm::clamp(t, 0.0, 1.0)));
                    }
                }
                for (const Normal& n : normals) {
                    // The lights' sums depend on the normal alone: once for both extremes.
                    const LightSums sums = lightSums(hit, n);
                    for (const dvec3 value : {radiance(hit, albedoLow, specularLow, n, sums),
                                              radiance(hit, albedoHigh, specularHigh, n, sums)}) {
                        low = glm::min(low, value);
                        high = glm::max(high, value);
                    }
                }
            }
        }
        return {r, low, high};
    }

    // The radiance at a hit for a given albedo, with the quad's own normal.
    dvec3 radiance(const Hit& hit, dvec3 albedo) const {
        return radiance(hit, albedo, dvec3(1), {objects_[hit.object].normal, false});
    }

    // The radiance at a hit for a given albedo, specular map factor and shading normal.
    dvec3 radiance(const Hit& hit, dvec3 albedo, dvec3 specularScale, Normal n) const {
        return radiance(hit, albedo, specularScale, n, lightSums(hit, n));
    }

    // Σ colour·diffuse and Σ colour·specular over the lights at a hit with shading normal n.
    struct LightSums {
        dvec3 diffuse{0}, specular{0};
    };
    LightSums lightSums(const Hit& hit, Normal n) const {
        const Object& o = objects_[hit.object];
        const scene::Specular& specular = o.quad->material.specular;
        const dvec3 v = glm::normalize(-hit.point);
        const int model = shading::specularConstant(specular.model);
        const int attenuation = shading::attenuationConstant(scene_.attenuation);
        const int exponent = referenceExponent(specular.shininess);
        LightSums sums;
        for (std::size_t i = 0; i < lights_.size(); ++i) {
            const dvec3 toLight = lights_[i].position - hit.point;
            const double minDistance2 = scene_.minLightDistance * scene_.minLightDistance;
            const shading::LightFactors f =
                n.mapped
                    ? shading::mappedLightFactors(model, attenuation, n.n, v, toLight,
                                                  o.lightHeights[i], specular.shininess, exponent,
                                                  minDistance2, 1.0 / scene_.minLightDistance)
                    : shading::lightFactors(model, attenuation, n.n, v, toLight, o.lightHeights[i],
                                            specular.shininess, exponent, minDistance2,
                                            1.0 / scene_.minLightDistance);
            sums.diffuse += lights_[i].color * f.diffuse;
            sums.specular += lights_[i].color * f.specular;
        }
        return sums;
    }

    dvec3 radiance(const Hit& hit, dvec3 albedo, dvec3 specularScale, Normal n,
                   const LightSums& sums) const {
        const scene::Material& material = objects_[hit.object].quad->material;
        const dvec3 specularColor =
            (material.specular.fromAlbedo ? albedo : material.specular.color) * specularScale;
        return viewed(hit, glm::normalize(-hit.point), n,
                      shading::surfaceRadiance(material.ambient, albedo, specularColor,
                                               sums.diffuse, sums.specular));
    }

    // The cosines of light i at a hit with shading normal n.
    shading::LightCosines cosines(const Hit& hit, dvec3 v, Normal n, std::size_t i) const {
        const Object& o = objects_[hit.object];
        const dvec3 toLight = lights_[i].position - hit.point;
        return n.mapped ? shading::mappedLightCosines(n.n, v, toLight, o.lightHeights[i])
                        : shading::lightCosines(n.n, v, toLight, o.lightHeights[i]);
    }

    // What the view shows at a hit instead of the radiance (forward.frag's viewLight): the
    // cut-off mask, or the first light's N·H or V·R as a ramp.
    dvec3 viewed(const Hit& hit, dvec3 v, Normal n, dvec3 radiance) const {
        if (view_ == shading::kViewFinal) return radiance;
        const Object& o = objects_[hit.object];
        bool cutOff = false;
        double cosine = 0;
        for (std::size_t i = 0; i < lights_.size(); ++i) {
            if (o.lightHeights[i] <= 0) continue;
            const shading::LightCosines c = cosines(hit, v, n, i);
            cutOff = cutOff || shading::phongCutOff(c);
            if (i == 0) cosine = view_ == shading::kViewNDotH ? c.nh : c.vr;
        }
        if (view_ == shading::kViewCutoff) return cutOff ? dvec3(1, 0, 1) : radiance;
        return shading::signedRamp(cosine);
    }

    // Bit i set where V·R > 0 for light i (in the cut-off view: where light i cuts Phong off);
    // 0 unless the object has Phong's cut-off or the view shows it.
    std::uint64_t cutOffSigns(const Hit& hit) const {
        const Object& o = objects_[hit.object];
        std::uint64_t signs = 0;
        if (!o.cutOff) return signs;
        const dvec3 v = glm::normalize(-hit.point);
        const Normal n = normalAt(o, uvOf(hit));
        for (std::size_t i = 0; i < lights_.size() && i < kSignBits; ++i) {
            const bool bit =
                o.lightHeights[i] > 0 &&
                (view_ == shading::kViewCutoff ? shading::phongCutOff(cosines(hit, v, n, i))
                                               : cosines(hit, v, n, i).vr > 0);
            if (bit) signs |= std::uint64_t{1} << i;
        }
        return signs;
    }

    // Light i's camera-relative position, and its height over object k's plane.
    dvec3 lightPosition(std::size_t i) const { return lights_.at(i).position; }
    double lightHeight(int k, std::size_t i) const { return objects_.at(k).lightHeights.at(i); }

  private:
    const scene::Scene& scene_;
    int view_;
    TextureCache textures_;
    std::vector<Light> lights_;
    std::vector<Object> objects_;
};

// docs/shading.md's ray through the centre of pixel (x, y) of a w×h image, row 0 at the top.
class PixelRays {
  public:
    PixelRays(const scene::Camera& camera, int w, int h)
        : frame_(scene::cameraFrame(camera)), t_(std::tan(glm::radians(camera.fovY) / 2)),
          aspect_(static_cast<double>(w) / h), w_(w), h_(h) {}
    dvec3 ray(int x, int y) const {
        const double ndcX = 2 * (x + 0.5) / w_ - 1, ndcY = 1 - 2 * (y + 0.5) / h_;
        return frame_.forward + ndcX * t_ * aspect_ * frame_.right + ndcY * t_ * frame_.up;
    }

  private:
    scene::CameraFrame frame_;
    double t_, aspect_;
    int w_, h_;
};

// The checks render() makes of its options.
void checkOptions(const Options& options) {
    if (options.width < 1 || options.height < 1)
        throw Error(ExitCode::Internal, "reference: image size must be at least 1×1");
    if (!(options.uvSlackTexels >= 0) || !std::isfinite(options.uvSlackTexels))
        throw Error(ExitCode::Internal, "reference: uvSlackTexels must be finite and ≥ 0");
    if (options.subTexelBits < 0 || options.subTexelBits > 30)
        throw Error(ExitCode::Internal, "reference: subTexelBits must be in 0..30");
}

// Marks pixels whose 3×3 neighbourhood (clamped) holds another object, or for cut-off objects
// another sign pattern of V·R, and pixels where a device's visibility is uncertain.
void markEdges(Result& result, const std::vector<std::uint64_t>& cutOffSigns,
               const std::vector<std::uint8_t>& uncertain) {
    const int w = result.width, h = result.height;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const std::size_t p = static_cast<std::size_t>(y) * w + x;
            bool edge = uncertain[p] != 0;
            for (int ny = std::max(y - 1, 0); ny <= std::min(y + 1, h - 1) && !edge; ++ny) {
                for (int nx = std::max(x - 1, 0); nx <= std::min(x + 1, w - 1); ++nx) {
                    const std::size_t q = static_cast<std::size_t>(ny) * w + nx;
                    if (result.hit[q] != result.hit[p] || cutOffSigns[q] != cutOffSigns[p]) {
                        edge = true;
                        break;
                    }
                }
            }
            result.edge[p] = edge;
        }
    }
}

// The display value in [0, 1] of a linear channel under the output's encoding.
double displayValue(double linear, const scene::ResolvedOutput& output) {
    const scene::GammaImplies gamma = scene::implies(output.gamma);
    // The rgba8 intermediate (a UNORM attachment) stores round(255·x)/255 before the compute
    // pass encodes: docs/shading.md's x̃. Quantizing twice changes nothing, so callers that
    // already hold x̃ get the same code.
    if (gamma.computePass && output.intermediate == scene::Intermediate::Rgba8)
        linear = std::nearbyint(shading::saturateDisplay(linear) * 255.0) / 255.0;
    return shading::displayEncode(gamma.shaderEncodes || gamma.computePass, gamma.srgbAttachment,
                                  shading::targetTransferConstant(output.transfer), linear,
                                  output.gammaValue);
}

} // namespace

std::array<double, 256> Options::exactSrgbDecodeTable() {
    std::array<double, 256> table{};
    for (int c = 0; c < 256; ++c)
        table[c] = shading::srgbDecode(c / 255.0);
    return table;
}

int referenceExponent(double shininess) {
    return shininess >= 1 && shininess <= 2047 && shininess == std::floor(shininess)
               ? int(shininess)
               : 0;
}

Result render(const scene::Scene& scene, const Options& options) {
    checkOptions(options);
    const int w = options.width, h = options.height;
    const Tracer tracer(scene, options);
    const VisibilityMargin margin(scene, w, h);
    const PixelRays rays(scene.camera, w, h);

    Result result;
    result.width = w;
    result.height = h;
    const std::size_t pixels = static_cast<std::size_t>(w) * h;
    const bool envelope = options.uvSlackTexels > 0;
    std::vector<std::uint64_t> cutOffSigns;
    std::vector<std::uint8_t> uncertain;
    // Per pixel: the radiance in double (thrice with the texture envelope) and what else the
    // edge test needs.
    const std::size_t bytesPerPixel = (envelope ? 9 : 3) * sizeof(double) + sizeof(int) + 10;
    allocating("the " + pixelsText(w, h) + " reference image", pixels * bytesPerPixel, [&] {
        result.radiance.resize(3 * pixels);
        result.hit.resize(pixels);
        result.edge.resize(pixels);
        if (envelope) {
            result.radianceLow.resize(3 * pixels);
            result.radianceHigh.resize(3 * pixels);
        }
        cutOffSigns.assign(pixels, 0);
        uncertain.assign(pixels, 0);
    });

    auto renderRow = [&](int y) {
        for (int x = 0; x < w; ++x) {
            const std::size_t p = static_cast<std::size_t>(y) * w + x;
            const Hit hit = tracer.trace(rays.ray(x, y));
            Tracer::Shaded shaded{scene.background, scene.background, scene.background};
            if (hit.object >= 0) {
                shaded = tracer.shade(hit, options.uvSlackTexels);
                cutOffSigns[p] = tracer.cutOffSigns(hit);
            }
            result.hit[p] = hit.object;
            uncertain[p] = margin.uncertain(x, y, hit.object);
            for (int c = 0; c < 3; ++c) {
                result.radiance[3 * p + c] = shaded.radiance[c];
                if (envelope) {
                    result.radianceLow[3 * p + c] = shaded.low[c];
                    result.radianceHigh[3 * p + c] = shaded.high[c];
                }
            }
        }
    };
    // Rows handed out one at a time: the workers touch disjoint pixels only.
    parallelFor(std::size_t(h), 1, [&](std::size_t y) { renderRow(int(y)); });
    markEdges(result, cutOffSigns, uncertain);
    return result;
}

void addEnvelope(const scene::Scene& scene, const Options& options, Result& result,
                 const std::vector<std::uint8_t>& where) {
    checkOptions(options);
    const int w = options.width, h = options.height;
    const std::size_t pixels = static_cast<std::size_t>(w) * h;
    if (result.width != w || result.height != h || result.radiance.size() != 3 * pixels ||
        where.size() != pixels || !(options.uvSlackTexels > 0))
        throw Error(ExitCode::Internal, "reference: an envelope for another image or no slack");
    result.radianceLow = result.radiance;
    result.radianceHigh = result.radiance;
    std::vector<int> marked;
    for (std::size_t p = 0; p < pixels; ++p)
        if (where[p] && result.hit[p] >= 0) marked.push_back(int(p));
    if (marked.empty()) return;
    const Tracer tracer(scene, options);
    const PixelRays rays(scene.camera, w, h);
    // Pixels handed out in runs: the workers touch disjoint pixels only.
    parallelFor(marked.size(), 64, [&](std::size_t k) {
        const int p = marked[k];
        const Hit hit = tracer.trace(rays.ray(p % w, p / w));
        if (hit.object < 0) return;
        const Tracer::Shaded shaded = tracer.shade(hit, options.uvSlackTexels);
        for (int c = 0; c < 3; ++c) {
            result.radianceLow[3 * std::size_t(p) + c] = shaded.low[c];
            result.radianceHigh[3 * std::size_t(p) + c] = shaded.high[c];
        }
    });
}

struct PixelTracer::Impl {
    Impl(const scene::Scene& scene, const Options& options)
        : scene(scene), tracer(scene, options), rays(scene.camera, options.width, options.height),
          width(options.width), height(options.height) {}
    const scene::Scene& scene;
    Tracer tracer;
    PixelRays rays;
    int width, height;
};

PixelTracer::PixelTracer(const scene::Scene& scene, const Options& options) {
    checkOptions(options);
    impl_ = std::make_unique<const Impl>(scene, options);
}

PixelTracer::~PixelTracer() = default;

SurfaceHit PixelTracer::trace(int x, int y) const {
    if (x < 0 || y < 0 || x >= impl_->width || y >= impl_->height)
        throw Error(ExitCode::Internal, "reference: pixel (" + std::to_string(x) + ", " +
                                            std::to_string(y) + ") is outside the image");
    const dvec3 ray = impl_->rays.ray(x, y);
    const Hit hit = impl_->tracer.trace(ray);
    return {.object = hit.object, .ray = ray, .point = hit.point, .plane = {hit.a, hit.b}};
}

glm::dvec3 PixelTracer::radiance(const SurfaceHit& hit) const {
    if (hit.object < 0) return impl_->scene.background;
    // Slack 0: the exact sample position, whose radiance render() keeps whatever its envelope.
    return impl_->tracer.shade({hit.object, hit.point, hit.plane.x, hit.plane.y}, 0).radiance;
}

SurfaceMaps PixelTracer::maps(const SurfaceHit& hit) const {
    if (hit.object < 0) return {};
    const auto values = impl_->tracer.mapValues({hit.object, hit.point, hit.plane.x, hit.plane.y});
    return {.normalTexel = values.normalTexel,
            .normal = values.normal,
            .specularFactor = values.specularFactor};
}

glm::dvec3 PixelTracer::toLight(const SurfaceHit& hit, std::size_t light) const {
    return impl_->tracer.lightPosition(light) - hit.point;
}

double PixelTracer::lightHeight(const SurfaceHit& hit, std::size_t light) const {
    return impl_->tracer.lightHeight(hit.object, light);
}

image::Image8 encodeDisplay(const Result& result, const scene::ResolvedOutput& output) {
    image::Image8 image;
    image.width = result.width;
    image.height = result.height;
    const std::size_t pixels = static_cast<std::size_t>(result.width) * result.height;
    image.rgba.resize(4 * pixels);
    for (std::size_t p = 0; p < pixels; ++p) {
        for (int c = 0; c < 3; ++c)
            image.rgba[4 * p + c] = encodeCode(result.radiance[3 * p + c], output);
        image.rgba[4 * p + 3] = 255;
    }
    return image;
}

std::uint8_t encodeCode(double linear, const scene::ResolvedOutput& output) {
    return static_cast<std::uint8_t>(std::lround(255 * displayValue(linear, output)));
}

} // namespace halfway::reference
