// What a scene file needs on the device whatever its settings: textures, samplers, layouts,
// texture descriptor sets and a cache of specialized pipelines. Built once per scene file;
// a setting that needs something new (a variant, a texture decode) builds it once and keeps it.
// A window asks for pipelines ahead of use: a worker thread compiles them in the background; a
// compile that fails there is kept as failed, not tried again.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <tuple>
#include <variant>
#include <vector>

#include "base/error.h"
#include "image/image.h"
#include "render/forward_pass.h"
#include "render/forward_shading.h"
#include "render/gamma_pass.h"
#include "render/textures.h"
#include "scene/scene.h"
#include "shader/spirv.h"
#include "vk/context.h"

namespace halfway::render {

// halfway's own modules (vk::loadModule: built in, or $HALFWAY_SPIRV_DIR).
ModuleSource builtinModules();

// What a forward pipeline is built for: its shading, the variant the shading makes of an object
// (ForwardShading::variant) and its attachments.
struct PipelineKey {
    // One of forwardShading()'s, or a learner's, which outlives the resources it is used with.
    const ForwardShading* shading = nullptr;
    ForwardVariant variant;
    ForwardTargets targets;
    auto operator<=>(const PipelineKey&) const = default;
};

// What of a scene its resources depend on: the objects and their textures (which, and how
// sampled). Scenes with the same key can share one SceneResources.
std::string resourcesKey(const scene::Scene& scene);

class SceneResources {
  public:
    // `drawable`: the objects that may ever be drawn (headless: the visible ones; a camera that
    // moves: every one). `log`, when set, hears one line per texture uploaded and per pipeline
    // compiled (the window's --verbose).
    SceneResources(const vk::Context& context, const scene::Scene& scene, std::vector<int> drawable,
                   ModuleSource modules = {}, std::function<void(const std::string&)> log = {});
    ~SceneResources();
    SceneResources(const SceneResources&) = delete;
    SceneResources& operator=(const SceneResources&) = delete;

    const std::vector<int>& drawable() const { return drawable_; }
    // Whether `scene` may be drawn over these resources: its objects' textures are the scene
    // file's (resourcesKey) and every object of `visible` is drawable.
    bool serves(const scene::Scene& scene, const std::vector<int>& visible) const;
    std::size_t objectCount() const { return objectCount_; }

    // The drawable objects' textures stored for `decode`, uploaded at the first request.
    const TextureSet& textures(scene::TextureDecode decode);
    // The drawable objects' normal or specular maps stored for `decode` (none: each map's own
    // encoding), uploaded at the first request.
    const TextureSet& maps(MaterialTexture map, std::optional<scene::MapDecode> decode);
    // The textures of `decode` and, where `maps` are on, the maps they read, uploaded now if
    // they are not yet (ahead of the settings that draw them).
    void upload(scene::TextureDecode decode, const MapReading& maps);
    // How object k's texture is read under `decode` (shading::kTexture*).
    int textureMode(scene::TextureDecode decode, int object);
    const ForwardLayouts& layouts(const ForwardShading& shading);
    // Object k's texture set (HW_SET_TEXTURE) for `decode` and, where `maps` are on, its maps;
    // null when it samples nothing.
    const ::vk::raii::DescriptorSet* textureSet(scene::TextureDecode decode, const MapReading& maps,
                                                const ForwardShading& shading, int object);
    // The pipeline of `key`, compiled at the first request and kept. One the worker is
    // compiling is waited for; one only queued is taken off the queue and compiled here; one
    // whose compile failed in the worker throws that compile's error (failure()).
    const ::vk::raii::Pipeline& pipeline(const PipelineKey& key);
    // Whether `key` is compiled (queues nothing).
    bool ready(const PipelineKey& key) const;
    bool ready(const GammaVariant& variant) const;
    // How soon the worker compiles a request: what the frames wait for (Needed) before what a
    // key press might want (Ahead), each in the order asked.
    enum class Urgency { Needed, Ahead };
    // Whether `key` is compiled; if not, queues it for the worker (once; a Needed request
    // moves an Ahead one forward; never one whose compile failed) and returns false. The
    // layouts of key.shading must exist (layouts()), as after any ForwardPass over them.
    // `owner`: who asks ahead (a live renderer), whose dropAhead() forgets its requests only.
    bool request(const PipelineKey& key, Urgency urgency = Urgency::Needed,
                 const void* owner = nullptr);
    // gamma.comp compiled for `variant` (a gammaVariantFor() result) with these resources'
    // modules, at the first call and kept; the worker's compile is waited for or taken over,
    // as pipeline() does.
    const GammaProgram& gammaProgram(const GammaVariant& variant);
    // As request(), for the gamma pass's program of `variant`.
    bool requestGamma(const GammaVariant& variant, Urgency urgency = Urgency::Needed,
                      const void* owner = nullptr);
    // The error of the worker's compile of `key` where it failed; none otherwise. A compile
    // that failed stays failed: it is logged once (collect()), never queued again, and
    // pipeline() or gammaProgram() throw its error.
    std::optional<Error> failure(const PipelineKey& key) const;
    std::optional<Error> failure(const GammaVariant& variant) const;
    // Forgets the Ahead requests of `owner` not started yet: the settings they were one key
    // press away from have changed, and the frames would wait behind them for what they need
    // now. What another owner asked for too stays queued for it (a split view's halves and the
    // single view share these resources).
    void dropAhead(const void* owner);
    // Logs what the worker finished since the last call ("... compiled in N ms (background)",
    // or the error of a compile that failed) on the calling thread, so that the log hook never
    // runs on the worker.
    void collect();
    // Blocks until the worker's queue is empty and nothing is being compiled.
    void waitIdle();

    int pipelinesCompiled() const;
    int pipelinesCompiledInBackground() const;
    int texturesUploaded() const { return uploads_; }

  private:
    struct TextureSets; // the descriptor sets of one (decode, maps, shading)
    // What a binding the object has no texture for samples (blankTexture), and with what.
    ::vk::ImageView blank(bool flatNormal);
    ::vk::Sampler blankSampler();
    std::optional<scene::MapDecode> mapUploadDecode(MaterialTexture map,
                                                    std::optional<scene::MapDecode> decode) const;
    const vk::Context& context_;
    scene::Scene scene_; // its objects' textures, read at the first request of a decode
    std::string key_;    // resourcesKey(scene_)
    std::vector<int> drawable_;
    std::size_t objectCount_ = 0;
    ModuleSource modules_;
    std::function<void(const std::string&)> log_;
    int uploads_ = 0;
    // Members in creation order; destruction runs bottom-up.
    std::map<scene::TextureDecode, TextureSet> textures_;
    std::map<std::pair<MaterialTexture, std::optional<scene::MapDecode>>, TextureSet> maps_;
    std::map<const ForwardShading*, ForwardLayouts> layouts_;
    // What an object samples for a texture or map it has not, made at first use (blank()).
    std::optional<vk::Image> blank_, flatNormal_;
    ::vk::raii::Sampler blankSampler_{nullptr};
    std::map<std::tuple<scene::TextureDecode, MapReading, const ForwardShading*>,
             std::unique_ptr<TextureSets>>
        textureSets_;
    // Each texture source decoded once, whatever decodes it is uploaded for.
    std::map<std::string, image::TextureData> decoded_;

    // The pipelines, and the worker's queue: guarded by mutex_. A std::map keeps references
    // valid across insertions, so a pipeline handed out stays where it is.
    ::vk::raii::Pipeline compile(const PipelineKey& key, const ForwardLayouts& layouts,
                                 bool background) const;
    // What the worker compiles: a forward pipeline (with its layouts) or a gamma program.
    using JobKey = std::variant<PipelineKey, GammaVariant>;
    struct Job {
        JobKey key;
        const ForwardLayouts* layouts; // a forward pipeline's; null for a gamma program
        Urgency urgency;
        std::vector<const void*> owners; // of an Ahead job: who asked for it
    };
    void work(std::stop_token stop);
    // Under mutex_: whether `key` is compiled, and queueing it (request()'s rules).
    bool compiledLocked(const JobKey& key) const;
    std::optional<Error> failureLocked(const JobKey& key) const;
    void queueLocked(const Job& job);
    // Under `lock`: waits for the worker's compile of `key`, or takes it off the queue.
    void takeOver(std::unique_lock<std::mutex>& lock, const JobKey& key);
    mutable std::mutex mutex_;
    std::condition_variable_any wake_; // a job queued, or one finished
    std::map<PipelineKey, ::vk::raii::Pipeline> pipelines_;
    std::map<GammaVariant, GammaProgram> gammaPrograms_;
    std::map<JobKey, Error> failed_; // the worker's compiles that threw, never queued again
    std::deque<Job> queue_;
    std::set<JobKey> running_;
    std::vector<std::string> finished_; // log lines of the worker's compiles, for collect()
    int background_ = 0;
    // Started at the first request(); declared last so that it stops and joins first.
    std::jthread worker_;
};

// Scene resources kept for the commands that render the same scenes under many settings
// (gallery, bench): scenes with the same resourcesKey share one SceneResources, so each texture
// is uploaded once per decode mode and each variant compiled once. Every object is drawable (as
// in the window), so that any camera and size can be rendered over them.
class SceneResourcesCache {
  public:
    // `log`: as SceneResources', for every scene's resources.
    explicit SceneResourcesCache(const vk::Context& context,
                                 std::function<void(const std::string&)> log = {});
    // The resources of `scene`'s key, built at the first request.
    std::shared_ptr<SceneResources> resources(const scene::Scene& scene);
    std::size_t size() const { return byKey_.size(); }

  private:
    const vk::Context& context_;
    std::function<void(const std::string&)> log_;
    std::map<std::string, std::shared_ptr<SceneResources>> byKey_;
};

} // namespace halfway::render
