// The scene resources: textures per decode mode, layouts, texture sets and the pipeline cache,
// each built at its first request.
#include "render/scene_resources.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <sstream>

#include "render/pipeline_interface.h"
#include "shading.h"
#include "vk/commands.h"
#include "vk/descriptors.h"
#include "vk/shader_module.h"

namespace halfway::render {
namespace {

// A 1×1 texture of `value`, ready to sample: white for a texture or a specular map, (0.5, 0.5, 1)
// for a normal map, which 2·texel − 1 makes the surface's own normal. Half floats hold 0.5
// exactly, where an 8-bit 128 would tilt the normal by 0.3°.
vk::Image blankTexture(const vk::Context& context, std::array<float, 4> value) {
    vk::Image image = vk::createImage(context, {.format = ::vk::Format::eR16G16B16A16Sfloat,
                                                .extent = {1, 1},
                                                .usage = ::vk::ImageUsageFlagBits::eSampled |
                                                         ::vk::ImageUsageFlagBits::eTransferDst});
    vk::submitAndWait(context, [&](const ::vk::raii::CommandBuffer& cmd) {
        vk::imageBarrier(cmd, *image.image, vk::ImageState::Undefined, vk::ImageState::TransferDst);
        cmd.clearColorImage(
            *image.image, ::vk::ImageLayout::eTransferDstOptimal,
            ::vk::ClearColorValue{.float32 = value},
            ::vk::ImageSubresourceRange{
                .aspectMask = ::vk::ImageAspectFlagBits::eColor, .levelCount = 1, .layerCount = 1});
        vk::imageBarrier(cmd, *image.image, vk::ImageState::TransferDst,
                         vk::ImageState::FragmentSampled);
    });
    return image;
}

// The variant and the attachments it was built for.
std::string describeKey(const PipelineKey& key) {
    return key.shading->describeKey(key.variant, key.targets);
}

} // namespace

std::string resourcesKey(const scene::Scene& scene) {
    const auto describe = [](const scene::Texture& texture) {
        return (texture.builtin.empty() ? "file " + texture.file.string()
                                        : "builtin " + texture.builtin) +
               " encoding " + std::to_string(int(texture.encoding)) + " filter " +
               std::to_string(int(texture.filter)) + (texture.mipmaps ? " mipmaps" : "");
    };
    std::string key = std::to_string(scene.objects.size()) + " objects";
    for (const auto& object : scene.objects) {
        const scene::Material& m = object.material;
        key += m.texture ? "; " + describe(*m.texture) : "; untextured";
        if (m.normalMap) key += ", normal map " + describe(*m.normalMap);
        if (m.specularMap) key += ", specular map " + describe(*m.specularMap);
    }
    return key;
}

ModuleSource builtinModules() {
    return [](const std::string& name) { return vk::loadModule(name); };
}

// The texture sets of one decode, map reading and shading: a set per drawable object with a
// texture or (maps on) a map, or per drawable object where the shading textures every object.
struct SceneResources::TextureSets {
    ::vk::raii::DescriptorPool pool{nullptr};
    std::vector<::vk::raii::DescriptorSet> sets;
    std::vector<int> setOf; // per object: index into sets, −1 without
};

SceneResources::SceneResources(const vk::Context& context, const scene::Scene& scene,
                               std::vector<int> drawable, ModuleSource modules,
                               std::function<void(const std::string&)> log)
    : context_(context), scene_(scene), key_(resourcesKey(scene)), drawable_(std::move(drawable)),
      objectCount_(scene.objects.size()), modules_(modules ? std::move(modules) : builtinModules()),
      log_(std::move(log)) {}

SceneResources::~SceneResources() = default;

bool SceneResources::serves(const scene::Scene& scene, const std::vector<int>& visible) const {
    return resourcesKey(scene) == key_ && std::all_of(visible.begin(), visible.end(), [&](int k) {
               return std::find(drawable_.begin(), drawable_.end(), k) != drawable_.end();
           });
}

const TextureSet& SceneResources::textures(scene::TextureDecode decode) {
    decode = uploadDecode(decode); // only the shader's reading differs (textureMode)
    auto found = textures_.find(decode);
    if (found == textures_.end()) {
        found =
            textures_.emplace(decode, TextureSet(context_, scene_, drawable_, decode, &decoded_))
                .first;
        for (const auto& texture : found->second.textures()) {
            ++uploads_;
            if (log_)
                log_("texture uploaded: " + texture.label + " for decode " +
                     std::string(scene::name(decode)));
        }
    }
    return found->second;
}

// Left to each map's own encoding, maps that all have one encoding are stored as that decode
// stores them: the two keys share one upload (a window's M from the scene's maps and back).
std::optional<scene::MapDecode>
SceneResources::mapUploadDecode(MaterialTexture map, std::optional<scene::MapDecode> decode) const {
    if (decode) return decode;
    std::optional<scene::TextureEncoding> shared;
    for (int k : drawable_) {
        const auto& texture = materialTexture(scene_.objects[std::size_t(k)].material, map);
        if (!texture) continue;
        if (shared && *shared != texture->encoding) return std::nullopt;
        shared = texture->encoding;
    }
    if (!shared) return std::nullopt;
    return *shared == scene::TextureEncoding::Srgb ? scene::MapDecode::Srgb
                                                   : scene::MapDecode::Linear;
}

const TextureSet& SceneResources::maps(MaterialTexture map,
                                       std::optional<scene::MapDecode> decode) {
    decode = mapUploadDecode(map, decode);
    const auto key = std::pair(map, decode);
    auto found = maps_.find(key);
    if (found == maps_.end()) {
        found = maps_.emplace(key, TextureSet(context_, scene_, drawable_, map, decode, &decoded_))
                    .first;
        for (const auto& texture : found->second.textures()) {
            ++uploads_;
            if (log_)
                log_(std::string(map == MaterialTexture::NormalMap ? "normal" : "specular") +
                     " map uploaded: " + texture.label);
        }
    }
    return found->second;
}

void SceneResources::upload(scene::TextureDecode decode, const MapReading& reading) {
    textures(decode);
    if (!reading.on) return;
    maps(MaterialTexture::NormalMap, reading.decode);
    maps(MaterialTexture::SpecularMap, reading.decode);
}

int SceneResources::textureMode(scene::TextureDecode decode, int object) {
    // From the texels alone, so that asking uploads nothing (a decode a key press away).
    const auto& texture = scene_.objects[std::size_t(object)].material.texture;
    if (!texture || std::find(drawable_.begin(), drawable_.end(), object) == drawable_.end())
        return shading::kTextureNone;
    const std::string source = textureSource(*texture);
    auto data = decoded_.find(source);
    if (data == decoded_.end()) data = decoded_.emplace(source, loadTextureData(*texture)).first;
    return textureBinding(*texture, data->second.isFloat(), decode).shaderMode;
}

const ForwardLayouts& SceneResources::layouts(const ForwardShading& shading) {
    auto found = layouts_.find(&shading);
    if (found == layouts_.end())
        found = layouts_.emplace(&shading, createForwardLayouts(context_, shading)).first;
    return found->second;
}

const ::vk::raii::DescriptorSet* SceneResources::textureSet(scene::TextureDecode decode,
                                                            const MapReading& maps,
                                                            const ForwardShading& shading,
                                                            int object) {
    decode = uploadDecode(decode); // as textures()
    auto& entry = textureSets_[{decode, maps, &shading}];
    if (!entry) {
        // What each binding the shading's texture set has samples: the albedo texture and,
        // with the maps on, the normal and specular maps.
        struct Source {
            std::uint32_t binding;
            const TextureSet* textures;
        };
        std::vector<Source> sources;
        const ForwardLayouts& layouts = this->layouts(shading);
        for (const auto& b : shading.setBindings(HW_SET_TEXTURE)) {
            const TextureSet* set = nullptr;
            if (b.binding == HW_BINDING_TEXTURE)
                set = &this->textures(decode);
            else if (maps.on && b.binding == HW_BINDING_NORMAL_MAP)
                set = &this->maps(MaterialTexture::NormalMap, maps.decode);
            else if (maps.on && b.binding == HW_BINDING_SPECULAR_MAP)
                set = &this->maps(MaterialTexture::SpecularMap, maps.decode);
            sources.push_back({b.binding, set});
        }
        entry = std::make_unique<TextureSets>();
        entry->setOf.assign(objectCount_, -1);
        std::vector<int> textured;
        for (int k : drawable_)
            if (shading.texturesEveryObject() ||
                std::any_of(sources.begin(), sources.end(), [&](const Source& source) {
                    return source.textures && source.textures->textureOf(k) >= 0;
                }))
                textured.push_back(k);
        if (!textured.empty() && !sources.empty()) {
            const ::vk::DescriptorPoolSize size{::vk::DescriptorType::eCombinedImageSampler,
                                                std::uint32_t(textured.size() * sources.size())};
            entry->pool = context_.device.createDescriptorPool(
                {.flags = ::vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet,
                 .maxSets = std::uint32_t(textured.size()),
                 .poolSizeCount = 1,
                 .pPoolSizes = &size});
            std::vector<::vk::DescriptorSetLayout> setLayouts(textured.size(), *layouts.texture);
            entry->sets = context_.device.allocateDescriptorSets(
                {.descriptorPool = *entry->pool,
                 .descriptorSetCount = std::uint32_t(setLayouts.size()),
                 .pSetLayouts = setLayouts.data()});
            for (std::size_t i = 0; i < textured.size(); ++i) {
                const int k = textured[i];
                entry->setOf[std::size_t(k)] = int(i);
                vk::DescriptorWriter writer;
                for (const Source& source : sources) {
                    // A binding the object has nothing for gets a blank texture: a variant
                    // without it does not read it, but lavapipe reads every descriptor of a set
                    // it binds, and a learner's shader reads what it declares.
                    const int texture = source.textures ? source.textures->textureOf(k) : -1;
                    writer.writeImage(
                        source.binding, ::vk::DescriptorType::eCombinedImageSampler,
                        texture >= 0 ? *source.textures->samplerOf(k) : blankSampler(),
                        texture >= 0 ? *source.textures->textures()[texture].image.view
                                     : blank(source.binding == HW_BINDING_NORMAL_MAP));
                }
                writer.update(context_.device, *entry->sets[i]);
            }
        }
    }
    const int index = entry->setOf[std::size_t(object)];
    return index < 0 ? nullptr : &entry->sets[std::size_t(index)];
}

::vk::Sampler SceneResources::blankSampler() {
    if (!*blankSampler_) blankSampler_ = context_.device.createSampler({});
    return *blankSampler_;
}

::vk::ImageView SceneResources::blank(bool flatNormal) {
    std::optional<vk::Image>& image = flatNormal ? flatNormal_ : blank_;
    if (!image)
        image = blankTexture(context_, flatNormal ? std::array<float, 4>{0.5f, 0.5f, 1, 1}
                                                  : std::array<float, 4>{1, 1, 1, 1});
    return *image->view;
}

::vk::raii::Pipeline SceneResources::compile(const PipelineKey& key, const ForwardLayouts& layouts,
                                             bool background) const {
    // Specialized in SPIR-V rather than through VkSpecializationInfo, so that dead code (the
    // sampler of an untextured variant) is gone before the driver or the validation layer sees
    // the module.
    const auto [vertexWords, fragmentWords] = key.shading->modules(modules_, key.variant);
    const ::vk::raii::ShaderModule vertex = vk::createShaderModule(context_, vertexWords);
    const ::vk::raii::ShaderModule fragment = vk::createShaderModule(context_, fragmentWords);
    // The pipeline cache must be externally synchronized: the worker compiles without one
    // (lavapipe's cache stores nothing that makes a compile cheaper).
    return createForwardPipeline(context_, *key.shading, layouts.pipeline, vertex, fragment,
                                 key.targets, !background);
}

void SceneResources::takeOver(std::unique_lock<std::mutex>& lock, const JobKey& key) {
    // The worker's compile of it would finish before one started here.
    wake_.wait(lock, [&] { return !running_.contains(key); });
    std::erase_if(queue_, [&](const Job& job) { return job.key == key; });
}

const ::vk::raii::Pipeline& SceneResources::pipeline(const PipelineKey& key) {
    const ForwardLayouts& layouts = this->layouts(*key.shading);
    std::unique_lock lock(mutex_);
    takeOver(lock, key);
    if (auto found = pipelines_.find(key); found != pipelines_.end()) return found->second;
    if (auto failed = failed_.find(key); failed != failed_.end()) throw failed->second;
    lock.unlock();
    ::vk::raii::Pipeline pipeline = compile(key, layouts, false);
    lock.lock();
    auto& kept = pipelines_.emplace(key, std::move(pipeline)).first->second;
    lock.unlock();
    if (log_) log_("pipeline compiled: " + describeKey(key));
    return kept;
}

const GammaProgram& SceneResources::gammaProgram(const GammaVariant& variant) {
    std::unique_lock lock(mutex_);
    takeOver(lock, variant);
    if (auto found = gammaPrograms_.find(variant); found != gammaPrograms_.end())
        return found->second;
    if (auto failed = failed_.find(variant); failed != failed_.end()) throw failed->second;
    lock.unlock();
    GammaProgram program = compileGamma(context_, variant, modules_("gamma.comp"));
    lock.lock();
    const GammaProgram& kept = gammaPrograms_.emplace(variant, std::move(program)).first->second;
    lock.unlock();
    if (log_) log_("gamma pass compiled: " + describeGamma(variant));
    return kept;
}

bool SceneResources::ready(const PipelineKey& key) const {
    std::lock_guard lock(mutex_);
    return pipelines_.contains(key);
}

bool SceneResources::ready(const GammaVariant& variant) const {
    std::lock_guard lock(mutex_);
    return gammaPrograms_.contains(variant);
}

bool SceneResources::compiledLocked(const JobKey& key) const {
    if (const auto* pipeline = std::get_if<PipelineKey>(&key))
        return pipelines_.contains(*pipeline);
    return gammaPrograms_.contains(std::get<GammaVariant>(key));
}

std::optional<Error> SceneResources::failureLocked(const JobKey& key) const {
    const auto failed = failed_.find(key);
    if (failed == failed_.end()) return std::nullopt;
    return failed->second;
}

std::optional<Error> SceneResources::failure(const PipelineKey& key) const {
    std::lock_guard lock(mutex_);
    return failureLocked(key);
}

std::optional<Error> SceneResources::failure(const GammaVariant& variant) const {
    std::lock_guard lock(mutex_);
    return failureLocked(variant);
}

void SceneResources::queueLocked(const Job& job) {
    // A compile that failed would fail again, every time it was asked for.
    if (running_.contains(job.key) || failed_.contains(job.key)) return;
    const auto queued = std::find_if(queue_.begin(), queue_.end(),
                                     [&](const Job& other) { return other.key == job.key; });
    if (queued != queue_.end()) {
        if (queued->urgency == Urgency::Needed) return;
        if (job.urgency == Urgency::Ahead) {
            for (const void* owner : job.owners)
                if (std::ranges::find(queued->owners, owner) == queued->owners.end())
                    queued->owners.push_back(owner);
            return;
        }
        queue_.erase(queued); // needed now: queued again below, before what is only ahead
    }
    // Needed jobs go after the Needed ones already queued, before every Ahead one.
    const auto at = job.urgency == Urgency::Ahead
                        ? queue_.end()
                        : std::find_if(queue_.begin(), queue_.end(), [](const Job& other) {
                              return other.urgency == Urgency::Ahead;
                          });
    queue_.insert(at, job);
    if (!worker_.joinable()) worker_ = std::jthread([this](std::stop_token stop) { work(stop); });
    wake_.notify_all();
}

bool SceneResources::request(const PipelineKey& key, Urgency urgency, const void* owner) {
    const auto layouts = layouts_.find(key.shading);
    if (layouts == layouts_.end())
        throw std::logic_error("scene resources: a request before the layouts were built");
    std::lock_guard lock(mutex_);
    if (compiledLocked(key)) return true;
    queueLocked({key, &layouts->second, urgency, {owner}});
    return false;
}

bool SceneResources::requestGamma(const GammaVariant& variant, Urgency urgency, const void* owner) {
    std::lock_guard lock(mutex_);
    if (compiledLocked(variant)) return true;
    queueLocked({variant, nullptr, urgency, {owner}});
    return false;
}

// The worker: one job at a time, from the front of the queue (Needed jobs first, see request()).
void SceneResources::work(std::stop_token stop) {
    // Below the frame's threads (render and rasterizer): a compile the frame does not wait for
    // should not take the cores from the one it does. Linux sets a nice value per thread.
    setpriority(PRIO_PROCESS, pid_t(syscall(SYS_gettid)), 10);
    std::unique_lock lock(mutex_);
    while (true) {
        wake_.wait(lock, stop, [&] { return !queue_.empty(); });
        if (stop.stop_requested()) return;
        const Job job = queue_.front();
        queue_.pop_front();
        running_.insert(job.key);
        lock.unlock();
        const auto start = std::chrono::steady_clock::now();
        std::optional<::vk::raii::Pipeline> pipeline;
        std::optional<GammaProgram> gamma;
        // A compile that throws is kept as failed (failed_): its key is never queued again,
        // collect() logs it once, and pipeline() or gammaProgram() throw its error on the render
        // thread, where errors are reported.
        std::optional<Error> failure;
        try {
            if (const auto* key = std::get_if<PipelineKey>(&job.key))
                pipeline.emplace(compile(*key, *job.layouts, true));
            else // without the pipeline cache, which only the render thread may use
                gamma.emplace(compileGamma(context_, std::get<GammaVariant>(job.key),
                                           modules_("gamma.comp"), false));
        } catch (const Error& e) {
            failure = e;
        } catch (const std::exception& e) {
            failure = Error(ExitCode::Internal, e.what());
        }
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        lock.lock();
        running_.erase(job.key);
        std::ostringstream line;
        line.precision(1);
        if (pipeline) {
            const PipelineKey& key = std::get<PipelineKey>(job.key);
            pipelines_.emplace(key, std::move(*pipeline));
            line << std::fixed << "pipeline compiled in " << ms
                 << " ms (background): " << describeKey(key);
        } else if (gamma) {
            line << std::fixed << "gamma pass compiled in " << ms
                 << " ms (background): " << describeGamma(gamma->variant);
            gammaPrograms_.emplace(gamma->variant, std::move(*gamma));
        } else {
            if (const auto* key = std::get_if<PipelineKey>(&job.key))
                line << "pipeline compile failed (background, not tried again): "
                     << describeKey(*key);
            else
                line << "gamma pass compile failed (background, not tried again): "
                     << describeGamma(std::get<GammaVariant>(job.key));
            line << ": " << failure->what();
            failed_.emplace(job.key, std::move(*failure));
        }
        if (pipeline) ++background_;
        finished_.push_back(line.str());
        wake_.notify_all();
    }
}

void SceneResources::dropAhead(const void* owner) {
    std::lock_guard lock(mutex_);
    std::erase_if(queue_, [&](Job& job) {
        if (job.urgency != Urgency::Ahead) return false;
        std::erase(job.owners, owner);
        return job.owners.empty();
    });
}

void SceneResources::collect() {
    std::vector<std::string> lines;
    {
        std::lock_guard lock(mutex_);
        lines.swap(finished_);
    }
    if (log_)
        for (const auto& line : lines)
            log_(line);
}

void SceneResources::waitIdle() {
    std::unique_lock lock(mutex_);
    wake_.wait(lock, [&] { return queue_.empty() && running_.empty(); });
}

int SceneResources::pipelinesCompiled() const {
    std::lock_guard lock(mutex_);
    return int(pipelines_.size());
}

int SceneResources::pipelinesCompiledInBackground() const {
    std::lock_guard lock(mutex_);
    return background_;
}

SceneResourcesCache::SceneResourcesCache(const vk::Context& context,
                                         std::function<void(const std::string&)> log)
    : context_(context), log_(std::move(log)) {}

std::shared_ptr<SceneResources> SceneResourcesCache::resources(const scene::Scene& scene) {
    auto& entry = byKey_[resourcesKey(scene)];
    if (!entry)
        entry = std::make_shared<SceneResources>(context_, scene, scene::allObjects(scene),
                                                 ModuleSource{}, log_);
    return entry;
}

} // namespace halfway::render
