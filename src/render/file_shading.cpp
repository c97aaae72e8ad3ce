// A learner's GLSL compiled, checked against the names table, relocated by name, and drawn as a
// forward shading of its own.
#include "render/file_shading.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "base/error.h"
#include "base/text.h"
#include "render/pipeline_interface.h"
#include "shader/named_interface.h"
#include "shading.h"
#include "shading/shading_constants.h"

namespace halfway::render {
namespace {

namespace fs = std::filesystem;
using shader::NamedInterface;
using shader::NamedType;
using shader::Scalar;

// What the fragment stage writes besides its own output for --exr and the NaN count: the same
// value at location 1 (a float32 attachment), copied after the learner's main has run.
constexpr const char* kLearnerMain = "hw_learner_main";

// The vertex buffer: every attribute of the names table, in location order.
constexpr std::uint32_t kAttributeFloats[] = {3, 3, 2, 3, 3};
constexpr std::uint32_t kVertexFloats = 14;

std::uint32_t attributeOffset(int location) {
    std::uint32_t floats = 0;
    for (int i = 0; i < location; ++i)
        floats += kAttributeFloats[i];
    return 4 * floats;
}

std::uint32_t alignUp(std::uint32_t value, std::uint32_t alignment) {
    return (value + alignment - 1) / alignment * alignment;
}

// A learner's file as compiled: its text, with the fragment stage's main renamed and a main that
// also writes location 1 appended when `linearOutput` names the output to copy.
shader::GlslSource withLinearOutput(shader::GlslSource source, const std::string& output) {
    std::string& text = source.text;
    // After the #version line: the rename, then #line so that messages keep the file's lines.
    std::size_t pos = 0;
    int line = 1;
    while (pos < text.size()) {
        const std::size_t end = std::min(text.find('\n', pos), text.size());
        const std::size_t first = text.find_first_not_of(" \t", pos);
        if (first < end && text.compare(first, 8, "#version") == 0) {
            text.insert(std::min(end + 1, text.size()),
                        std::string(end == text.size() ? "\n" : "") + "#define main " +
                            kLearnerMain + "\n#line " + std::to_string(line + 1) + "\n");
            text += "\n#undef main\nlayout(location = 1) out vec4 " +
                    std::string(kLinearOutputName) + ";\nvoid main() {\n    " + kLearnerMain +
                    "();\n    " + kLinearOutputName + " = " + output + ";\n}\n";
            return source;
        }
        pos = end + 1;
        ++line;
    }
    return source; // no #version: the first compile has said so already
}

std::string fileName(const fs::path& path) {
    return path.string();
}

// The relocation of one module: blocks at HW_SET_OBJECT by `blockBindings`, samplers at
// HW_SET_TEXTURE by name (the maps' names, else the object's texture), varyings and attributes at
// the names table's locations (the learner's own varyings after them, by `ownLocations`).
shader::Relocation relocation(const NamedInterface& names,
                              const std::map<std::string, std::uint32_t>& blockBindings,
                              const std::map<std::string, std::uint32_t>& ownLocations) {
    shader::Relocation r;
    for (const shader::NamedBlock& b : names.uniformBlocks)
        r.descriptors[b.variable] = {HW_SET_OBJECT, blockBindings.at(b.typeName)};
    for (const shader::NamedResource& s : names.resources)
        if (s.sampler2D) r.descriptors[s.variable] = {HW_SET_TEXTURE, samplerBinding(s.name)};
    const bool vertex = names.stage == shader::Stage::Vertex;
    auto locate = [&](const std::vector<shader::NamedVarying>& list, NameKind kind) {
        for (const shader::NamedVarying& v : list) {
            std::uint32_t location = 0;
            if (const ShaderName* row = findName(v.name, kind))
                location = std::uint32_t(row->id);
            else if (auto own = ownLocations.find(v.name); own != ownLocations.end())
                location = own->second;
            else if (v.name == kLinearOutputName)
                location = 1;
            else
                location = v.location; // the fragment's one output, checked to be 0
            if (v.inBlock) {
                r.variableLocations[v.variable] = ~0u;
                r.memberLocations[{v.blockType, v.member}] = location;
            } else {
                r.variableLocations[v.variable] = location;
            }
        }
    };
    locate(vertex ? names.inputs : names.outputs, vertex ? NameKind::Attribute : NameKind::Varying);
    locate(vertex ? names.outputs : names.inputs, NameKind::Varying);
    return r;
}

std::vector<FedConstant> fedConstants(const NamedInterface& names) {
    std::vector<FedConstant> out;
    for (const shader::NamedConstant& k : names.constants)
        if (const ShaderName* row = findName(k.name, NameKind::Uniform))
            out.push_back({UniformId(row->id), k.constantId, k.type});
    return out;
}

} // namespace

std::string ShaderFiles::describe() const {
    if (vertex && fragment) return vertex->string() + " + " + fragment->string();
    return vertex ? vertex->string() : fragment ? fragment->string() : "";
}

FileProgram compileFiles(const ShaderFiles& files, const ShaderLibrary& library) {
    using shader::GlslStage;
    const shader::GlslOptions options{.systemIncludes = {library.directory}};
    const fs::path fragmentPath =
        files.fragment ? *files.fragment : library.directory / "halfway.frag";
    FileProgram program;
    program.name = files.vertex ? fileName(*files.vertex) + " + " + fileName(fragmentPath)
                                : fileName(fragmentPath);
    // Each stage alone: glslang links an interface block only when both stages declare its
    // members in one order, and halfway matches varyings by name whatever the order.
    auto compile = [&](const shader::GlslSource& source, double* ms) {
        shader::GlslTimes times;
        shader::Words words =
            std::move(shader::compileGlsl(std::span(&source, 1), options, &times).front().words);
        if (ms) *ms = times.milliseconds;
        return words;
    };
    const shader::GlslSource fragmentSource = shader::readGlsl(fragmentPath, GlslStage::Fragment);
    std::optional<shader::GlslSource> vertexSource;
    if (files.vertex) vertexSource = shader::readGlsl(*files.vertex, GlslStage::Vertex);
    // Both stages' errors at once.
    std::vector<std::string> problems;
    shader::Words vertex = library.learnerVertex, fragment;
    if (vertexSource) try {
            vertex = compile(*vertexSource, &program.vertexGlslangMs);
        } catch (const Error& e) {
            problems.push_back(e.what());
        }
    try {
        fragment = compile(fragmentSource, &program.glslangMs);
    } catch (const Error& e) {
        problems.push_back(e.what());
    }
    if (!problems.empty()) throwInput(joined(problems, "\n"));

    NamedInterface fragmentNames = shader::reflectNamed(fragment, fileName(fragmentPath));
    NamedInterface vertexNames =
        shader::reflectNamed(vertex, files.vertex ? fileName(*files.vertex) : "learner.vert");

    // The check: both stages, every problem at once.
    std::map<std::string, NamedType> vertexOut, fragmentIn;
    for (const auto& v : vertexNames.outputs)
        vertexOut[v.name] = v.type;
    for (const auto& v : fragmentNames.inputs)
        fragmentIn[v.name] = v.type;
    auto names = [](const std::map<std::string, NamedType>& m) {
        std::set<std::string> out;
        for (const auto& [name, type] : m)
            out.insert(name);
        return out;
    };
    const std::string& fragmentText = fragmentSource.text;
    if (vertexSource) {
        problems = checkStage(vertexNames, fileName(*files.vertex), vertexSource->text, true,
                              names(fragmentIn));
        for (const shader::NamedVarying& v : fragmentNames.inputs) {
            const auto written = vertexOut.find(v.name);
            const std::string where = fileName(fragmentPath) + ":" +
                                      std::to_string(declarationLine(fragmentText, v.name)) + ": ";
            if (written == vertexOut.end()) {
                if (findName(v.name, NameKind::Varying))
                    problems.push_back(where + "input `" + v.name + "` is not written by " +
                                       fileName(*files.vertex));
            } else if (!(written->second == v.type)) {
                problems.push_back(where + "input `" + v.name + "` is " + shader::toString(v.type) +
                                   ", " + fileName(*files.vertex) + " writes " +
                                   shader::toString(written->second));
            }
        }
    }
    for (std::string& p : checkStage(fragmentNames, fileName(fragmentPath), fragmentText,
                                     vertexSource.has_value(), names(vertexOut)))
        problems.push_back(std::move(p));
    if (fragmentNames.outputs.empty())
        problems.push_back(fileName(fragmentPath) +
                           ": writes no output; halfway takes one vec4 at location 0");
    if (!problems.empty()) throwInput(joined(problems, "\n"));

    // The fragment stage once more, also writing location 1.
    shader::Words fragmentLinear =
        compile(withLinearOutput(fragmentSource, fragmentNames.outputs.front().name), nullptr);
    const NamedInterface linearNames = shader::reflectNamed(fragmentLinear, fileName(fragmentPath));

    // Each stage's blocks (the default one included) at a binding of their own.
    std::map<std::string, std::uint32_t> vertexBindings, fragmentBindings;
    std::uint32_t offset = 0;
    for (const NamedInterface* stage : {&vertexNames, &fragmentNames})
        for (const shader::NamedBlock& b : stage->uniformBlocks) {
            const auto binding = std::uint32_t(program.blocks.size());
            (stage == &vertexNames ? vertexBindings : fragmentBindings)[b.typeName] = binding;
            FedBlock fed{.name = b.typeName, .binding = binding, .offset = offset, .size = b.size};
            for (const shader::NamedMember& m : b.members)
                fed.members.push_back({UniformId(findName(m.name, NameKind::Uniform)->id), m});
            offset = alignUp(offset + std::max<std::uint32_t>(b.size, 16),
                             HW_MAX_UNIFORM_OFFSET_ALIGNMENT);
            program.blocks.push_back(std::move(fed));
        }
    program.blockStride = std::max<std::uint32_t>(offset, HW_MAX_UNIFORM_OFFSET_ALIGNMENT);

    // The learner's own varyings after the table's locations.
    std::map<std::string, std::uint32_t> own;
    std::uint32_t next = 0;
    for (const ShaderName& row : shaderNames())
        if (row.kind == NameKind::Varying)
            next = std::max(next, std::uint32_t(row.id) + row.type.columns);
    for (const shader::NamedVarying& v : vertexNames.outputs)
        if (!findName(v.name, NameKind::Varying) && !own.count(v.name)) {
            own[v.name] = next;
            next += v.type.columns * std::max<std::uint32_t>(v.type.arraySize, 1);
        }

    program.vertex = shader::relocate(vertex, relocation(vertexNames, vertexBindings, own));
    program.fragment = shader::relocate(fragment, relocation(fragmentNames, fragmentBindings, own));
    program.fragmentLinear =
        shader::relocate(fragmentLinear, relocation(linearNames, fragmentBindings, own));
    program.vertexConstants = fedConstants(vertexNames);
    program.fragmentConstants = fedConstants(fragmentNames);
    for (const NamedInterface* stage : {&vertexNames, &fragmentNames})
        for (const shader::NamedResource& r : stage->resources)
            if (r.sampler2D) program.samplers.insert(samplerBinding(r.name));
    for (const shader::NamedVarying& a : vertexNames.inputs)
        program.attributes.push_back(findName(a.name, NameKind::Attribute)->id);
    return program;
}

namespace {

// The value of one name for one object of a frame.
struct FeedContext {
    const scene::Scene& scene;
    const GpuScene& gpuScene;
    const ForwardOptions& options;
    int object;
    int textureMode;
};

// Writes `values` (a float, int or bool each, as the member's scalar says) into the member.
void store(char* block, const shader::NamedMember& m, std::span<const double> values) {
    const NamedType& t = m.type;
    const std::uint32_t elements = std::max<std::uint32_t>(t.arraySize, 1);
    const std::uint32_t perElement = t.vecsize * t.columns;
    for (std::uint32_t e = 0; e < elements; ++e)
        for (std::uint32_t c = 0; c < t.columns; ++c)
            for (std::uint32_t r = 0; r < t.vecsize; ++r) {
                const std::size_t index = e * perElement + c * t.vecsize + r;
                const double v = index < values.size() ? values[index] : 0.0;
                char* at = block + m.offset + e * m.arrayStride + c * m.matrixStride + 4 * r;
                if (t.scalar == Scalar::Float) {
                    const float f = float(v);
                    std::memcpy(at, &f, 4);
                } else {
                    const std::int32_t i = std::int32_t(v);
                    std::memcpy(at, &i, 4);
                }
            }
}

void pushVec3(std::vector<double>& out, const glm::dvec3& v) {
    out.insert(out.end(), {v.x, v.y, v.z});
}
void pushMat4(std::vector<double>& out, const glm::dmat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            out.push_back(m[c][r]);
}

std::vector<double> valueOf(UniformId id, const FeedContext& f) {
    const scene::Quad& quad = f.scene.objects[std::size_t(f.object)];
    const scene::Material& m = quad.material;
    const auto& lights = f.scene.lights;
    std::vector<double> v;
    switch (id) {
    case UniformId::ViewPos:
        pushVec3(v, f.scene.camera.position);
        break;
    case UniformId::LightPos:
        pushVec3(v, lights.empty() ? glm::dvec3(0) : lights[0].position);
        break;
    case UniformId::LightColor:
        pushVec3(v, lights.empty() ? glm::dvec3(0) : lights[0].color);
        break;
    case UniformId::LightPositions:
        for (const scene::Light& l : lights)
            pushVec3(v, l.position);
        break;
    case UniformId::LightColors:
        for (const scene::Light& l : lights)
            pushVec3(v, l.color);
        break;
    case UniformId::LightCount:
        v.push_back(double(lights.size()));
        break;
    case UniformId::Shininess:
        v.push_back(m.specular.shininess);
        break;
    case UniformId::Blinn:
        v.push_back(m.specular.model == scene::SpecularModel::BlinnPhong ? 1 : 0);
        break;
    case UniformId::SpecularModel:
        v.push_back(shading::specularConstant(m.specular.model));
        break;
    case UniformId::Gamma:
        v.push_back(f.options.encode == shading::kEncodeShader ? 1 : 0);
        break;
    case UniformId::Transfer:
        v.push_back(f.options.transfer);
        break;
    case UniformId::GammaValue:
        v.push_back(f.options.gammaValue);
        break;
    case UniformId::Attenuation:
        v.push_back(f.options.attenuation);
        break;
    case UniformId::MinLightDistance:
        v.push_back(f.options.minLightDistance);
        break;
    case UniformId::TextureMode:
        v.push_back(f.textureMode);
        break;
    case UniformId::Albedo:
        pushVec3(v, m.albedo);
        break;
    case UniformId::Ambient:
        v.push_back(m.ambient);
        break;
    case UniformId::SpecularColor:
        pushVec3(v, m.specular.fromAlbedo ? m.albedo : m.specular.color);
        break;
    case UniformId::SpecularFromAlbedo:
        v.push_back(m.specular.fromAlbedo ? 1 : 0);
        break;
    case UniformId::NormalStrength:
        v.push_back(m.normalStrength);
        break;
    case UniformId::Model:
        pushMat4(v, glm::dmat4(1.0));
        break;
    case UniformId::View:
        pushMat4(v, f.gpuScene.view);
        break;
    case UniformId::Projection:
        pushMat4(v, f.gpuScene.projection);
        break;
    }
    return v;
}

std::uint32_t bitsOf(double value, Scalar type) {
    if (type == Scalar::Float) {
        const float f = float(value);
        std::uint32_t bits = 0;
        std::memcpy(&bits, &f, 4);
        return bits;
    }
    return std::uint32_t(std::int32_t(value));
}

// Where a name that may be a specialization constant lives in a pipeline's key (a
// ForwardVariant): `keep` copies that field of the settings' variant, `value` reads the
// constant's value back from a key.
struct ConstantField {
    UniformId id;
    void (*keep)(const ForwardVariant& from, ForwardVariant& to);
    double (*value)(const ForwardVariant& key);
};
constexpr ConstantField kConstantFields[] = {
    {UniformId::Blinn,
     [](const ForwardVariant& f, ForwardVariant& t) { t.specularModel = f.specularModel; },
     [](const ForwardVariant& k) {
         return double(k.specularModel == shading::kSpecularBlinnPhong);
     }},
    {UniformId::SpecularModel,
     [](const ForwardVariant& f, ForwardVariant& t) { t.specularModel = f.specularModel; },
     [](const ForwardVariant& k) { return double(k.specularModel); }},
    {UniformId::Gamma, [](const ForwardVariant& f, ForwardVariant& t) { t.encode = f.encode; },
     [](const ForwardVariant& k) { return double(k.encode == shading::kEncodeShader); }},
    {UniformId::Transfer,
     [](const ForwardVariant& f, ForwardVariant& t) { t.transfer = f.transfer; },
     [](const ForwardVariant& k) { return double(k.transfer); }},
    {UniformId::GammaValue,
     [](const ForwardVariant& f, ForwardVariant& t) { t.gammaValue = f.gammaValue; },
     [](const ForwardVariant& k) { return double(k.gammaValue); }},
    {UniformId::Attenuation,
     [](const ForwardVariant& f, ForwardVariant& t) { t.attenuation = f.attenuation; },
     [](const ForwardVariant& k) { return double(k.attenuation); }},
    {UniformId::LightCount,
     [](const ForwardVariant& f, ForwardVariant& t) { t.lightCount = f.lightCount; },
     [](const ForwardVariant& k) { return double(k.lightCount); }},
    {UniformId::TextureMode,
     [](const ForwardVariant& f, ForwardVariant& t) { t.textureMode = f.textureMode; },
     [](const ForwardVariant& k) { return double(k.textureMode); }},
};

const ConstantField* constantField(UniformId id) {
    for (const ConstantField& field : kConstantFields)
        if (field.id == id) return &field;
    return nullptr;
}

class FileShading final : public ForwardShading {
  public:
    explicit FileShading(FileProgram program) : program_(std::move(program)) {}

    scene::ShaderKind kind() const override { return scene::ShaderKind::Specialized; }
    // The frame set is the specialized pipelines' (unused by the learner's stages, so that
    // FrameInputs fills it as for every shading); the rest comes from the program.
    ForwardStages stages() const override { return {"forward.vert", "forward.frag"}; }
    bool objectSet() const override { return true; }
    std::uint32_t pushConstantSize() const override { return 0; }
    bool needsDepth(std::size_t visible) const override { return visible > 1; }
    bool texturesEveryObject() const override { return !program_.samplers.empty(); }

    std::vector<::vk::DescriptorSetLayoutBinding> setBindings(std::uint32_t set) const override {
        const auto stages =
            ::vk::ShaderStageFlagBits::eVertex | ::vk::ShaderStageFlagBits::eFragment;
        std::vector<::vk::DescriptorSetLayoutBinding> out;
        if (set == HW_SET_TEXTURE)
            for (std::uint32_t binding : program_.samplers)
                out.push_back({.binding = binding,
                               .descriptorType = ::vk::DescriptorType::eCombinedImageSampler,
                               .descriptorCount = 1,
                               .stageFlags = stages});
        if (set == HW_SET_OBJECT)
            for (const FedBlock& b : program_.blocks)
                out.push_back({.binding = b.binding,
                               .descriptorType = ::vk::DescriptorType::eUniformBufferDynamic,
                               .descriptorCount = 1,
                               .stageFlags = stages});
        if (set == HW_SET_FRAME) return ForwardShading::setBindings(set);
        return out;
    }

    std::size_t objectBlockSize() const override { return program_.blockStride; }
    std::vector<ObjectBinding> objectBindings() const override {
        std::vector<ObjectBinding> out;
        for (const FedBlock& b : program_.blocks)
            out.push_back({.binding = b.binding, .offset = b.offset, .size = b.size});
        return out;
    }
    void writeObjects(void* objects, const scene::Scene& scene, const GpuScene& gpuScene,
                      const ForwardOptions& options,
                      std::span<const int> textureModes) const override {
        char* base = static_cast<char*>(objects);
        for (std::size_t k = 0; k < scene.objects.size(); ++k) {
            const FeedContext context{scene, gpuScene, options, int(k),
                                      k < textureModes.size() ? textureModes[k] : 0};
            for (const FedBlock& b : program_.blocks) {
                char* block = base + k * program_.blockStride + b.offset;
                std::memset(block, 0, b.size);
                for (const FedMember& m : b.members)
                    store(block, m.member, valueOf(m.id, context));
            }
        }
    }

    std::uint32_t vertexStride() const override { return 4 * kVertexFloats; }
    std::vector<::vk::VertexInputAttributeDescription> vertexAttributes() const override {
        std::vector<::vk::VertexInputAttributeDescription> out;
        for (int location : program_.attributes)
            out.push_back({.location = std::uint32_t(location),
                           .binding = 0,
                           .format = kAttributeFloats[location] == 2
                                         ? ::vk::Format::eR32G32Sfloat
                                         : ::vk::Format::eR32G32B32Sfloat,
                           .offset = attributeOffset(location)});
        return out;
    }
    void writeVertices(void* vertices, const scene::Scene& scene,
                       const GpuScene& gpuScene) const override {
        float* out = static_cast<float*>(vertices);
        const glm::dvec3 eye = scene.camera.position;
        for (std::size_t k = 0; k < scene.objects.size(); ++k) {
            const scene::Quad& quad = scene.objects[k];
            const glm::dvec3 n = quad.normal, t = quad.tangent, b = glm::cross(n, t);
            const gpu::GpuObject& object = gpuScene.objects[k];
            for (int i = 0; i < gpuScene.vertexCount[k]; ++i) {
                const glm::dvec3 p = eye + glm::dvec3(glm::vec3(object.polygon[i]));
                const double data[kVertexFloats] = {p.x,
                                                    p.y,
                                                    p.z,
                                                    n.x,
                                                    n.y,
                                                    n.z,
                                                    object.polygonPlane[i].z,
                                                    object.polygonPlane[i].w,
                                                    t.x,
                                                    t.y,
                                                    t.z,
                                                    b.x,
                                                    b.y,
                                                    b.z};
                float* vertex = out + (k * HW_MAX_POLYGON + std::size_t(i)) * kVertexFloats;
                for (std::uint32_t c = 0; c < kVertexFloats; ++c)
                    vertex[c] = float(data[c]);
            }
        }
    }

    // Only what the program's constants read enters the key: a pipeline per value it sees.
    ForwardVariant variant(const scene::Scene& scene, int object, int textureMode,
                           const ForwardOptions& options, bool writeLinear) const override {
        const ForwardVariant all = variantOf(scene, object, textureMode, options, writeLinear);
        ForwardVariant v{};
        v.writeLinear = all.writeLinear;
        for (const auto* list : {&program_.vertexConstants, &program_.fragmentConstants})
            for (const FedConstant& c : *list)
                if (const ConstantField* field = constantField(c.id)) field->keep(all, v);
        return v;
    }

    std::pair<shader::Words, shader::Words> modules(const ModuleSource&,
                                                    const ForwardVariant& v) const override {
        auto values = [&](const std::vector<FedConstant>& list) {
            std::vector<shader::SpecValue> out;
            for (const FedConstant& c : list) {
                const ConstantField* field = constantField(c.id);
                out.push_back({c.constantId, bitsOf(field ? field->value(v) : 0.0, c.type)});
            }
            return out;
        };
        const shader::Words& fragment = v.writeLinear ? program_.fragmentLinear : program_.fragment;
        return {
            shader::specialize(program_.vertex, values(program_.vertexConstants), program_.name),
            shader::specialize(fragment, values(program_.fragmentConstants), program_.name)};
    }

    std::size_t frameBlockSize() const override { return sizeof(gpu::GpuFrame); }
    void writeFrame(void* block, const scene::Scene&, const GpuScene& gpuScene,
                    const ForwardOptions&) const override {
        std::memcpy(block, &gpuScene.frame, sizeof(gpuScene.frame));
    }
    void fillDraw(ForwardDraw& draw, const scene::Scene&, int) const override {
        draw.objectBlock = !program_.blocks.empty();
    }

    std::string describe(const ForwardVariant& v) const override {
        return "pipeline forward: " + program_.name + constantsText(v) +
               (v.writeLinear ? " +linear" : "");
    }
    std::string describeKey(const ForwardVariant& v, const ForwardTargets& targets) const override {
        return program_.name + constantsText(v) + (v.writeLinear ? " +linear" : "") +
               " display=" + ::vk::to_string(targets.display) + (targets.depth ? " +depth" : "");
    }

  private:
    std::string constantsText(const ForwardVariant& v) const {
        if (program_.vertexConstants.empty() && program_.fragmentConstants.empty()) return "";
        return " constants: " + describeVariant(v);
    }
    FileProgram program_;
};

} // namespace

std::shared_ptr<const ForwardShading> fileShading(FileProgram program) {
    return std::make_shared<FileShading>(std::move(program));
}

} // namespace halfway::render
