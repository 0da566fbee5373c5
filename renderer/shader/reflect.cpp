#include "shader/reflect.h"

#include <spirv_cross_c.h>

#include <algorithm>
#include <map>
#include <utility>

namespace prism::shader {

namespace {

// Owns one SPIRV-Cross context; every handle it hands out dies with it.
struct Context {
    spvc_context ctx = nullptr;
    std::string lastError;
    Context() {
        spvc_context_create(&ctx);
        spvc_context_set_error_callback(
            ctx, [](void* self, const char* msg) { static_cast<Context*>(self)->lastError = msg; }, this);
    }
    ~Context() { spvc_context_destroy(ctx); }
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;
};

VkShaderStageFlags stageOf(SpvExecutionModel model) {
    switch (model) {
        case SpvExecutionModelVertex: return VK_SHADER_STAGE_VERTEX_BIT;
        case SpvExecutionModelTessellationControl: return VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT;
        case SpvExecutionModelTessellationEvaluation: return VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT;
        case SpvExecutionModelGeometry: return VK_SHADER_STAGE_GEOMETRY_BIT;
        case SpvExecutionModelFragment: return VK_SHADER_STAGE_FRAGMENT_BIT;
        case SpvExecutionModelGLCompute: return VK_SHADER_STAGE_COMPUTE_BIT;
        default: return 0;
    }
}

VkFormat vertexFormat(spvc_basetype base, unsigned width, unsigned vecsize) {
    if (vecsize < 1 || vecsize > 4) return VK_FORMAT_UNDEFINED;
    static const VkFormat f32[] = {VK_FORMAT_R32_SFLOAT, VK_FORMAT_R32G32_SFLOAT, VK_FORMAT_R32G32B32_SFLOAT,
                                   VK_FORMAT_R32G32B32A32_SFLOAT};
    static const VkFormat i32[] = {VK_FORMAT_R32_SINT, VK_FORMAT_R32G32_SINT, VK_FORMAT_R32G32B32_SINT,
                                   VK_FORMAT_R32G32B32A32_SINT};
    static const VkFormat u32[] = {VK_FORMAT_R32_UINT, VK_FORMAT_R32G32_UINT, VK_FORMAT_R32G32B32_UINT,
                                   VK_FORMAT_R32G32B32A32_UINT};
    static const VkFormat f16[] = {VK_FORMAT_R16_SFLOAT, VK_FORMAT_R16G16_SFLOAT, VK_FORMAT_R16G16B16_SFLOAT,
                                   VK_FORMAT_R16G16B16A16_SFLOAT};
    static const VkFormat f64[] = {VK_FORMAT_R64_SFLOAT, VK_FORMAT_R64G64_SFLOAT, VK_FORMAT_R64G64B64_SFLOAT,
                                   VK_FORMAT_R64G64B64A64_SFLOAT};
    const unsigned i = vecsize - 1;
    switch (base) {
        case SPVC_BASETYPE_FP32: return width == 32 ? f32[i] : VK_FORMAT_UNDEFINED;
        case SPVC_BASETYPE_INT32: return i32[i];
        case SPVC_BASETYPE_UINT32: return u32[i];
        case SPVC_BASETYPE_FP16: return f16[i];
        case SPVC_BASETYPE_FP64: return f64[i];
        default: return VK_FORMAT_UNDEFINED;
    }
}

// Descriptor arrays: product of the dimensions; a runtime (unsized) dimension is reported as count 0.
Result<std::pair<uint32_t, bool>> arrayCount(spvc_type type, const std::string& what) {
    uint32_t count = 1;
    bool runtime = false;
    for (unsigned d = 0; d < spvc_type_get_num_array_dimensions(type); ++d) {
        if (!spvc_type_array_dimension_is_literal(type, d))
            return fail("%s: array size from a specialization constant is not supported", what.c_str());
        const uint32_t n = spvc_type_get_array_dimension(type, d);
        if (n == 0) runtime = true;
        else count *= n;
    }
    return std::pair{runtime ? 0u : count, runtime};
}

// A stage variable's type as GLSL spells it, arrays included, so that two stages' types compare as strings.
std::string typeName(spvc_compiler comp, spvc_type t) {
    std::string out;
    const spvc_basetype base = spvc_type_get_basetype(t);
    if (base == SPVC_BASETYPE_STRUCT) {
        out = "struct {";
        for (unsigned m = 0; m < spvc_type_get_num_member_types(t); ++m)
            out += (m ? ", " : " ") + typeName(comp, spvc_compiler_get_type_handle(comp, spvc_type_get_member_type(t, m)));
        out += " }";
    } else {
        const char* scalar = "?";
        const char* prefix = "";
        switch (base) {
            case SPVC_BASETYPE_BOOLEAN: scalar = "bool", prefix = "b"; break;
            case SPVC_BASETYPE_INT8: scalar = "int8_t", prefix = "i8"; break;
            case SPVC_BASETYPE_UINT8: scalar = "uint8_t", prefix = "u8"; break;
            case SPVC_BASETYPE_INT16: scalar = "int16_t", prefix = "i16"; break;
            case SPVC_BASETYPE_UINT16: scalar = "uint16_t", prefix = "u16"; break;
            case SPVC_BASETYPE_INT32: scalar = "int", prefix = "i"; break;
            case SPVC_BASETYPE_UINT32: scalar = "uint", prefix = "u"; break;
            case SPVC_BASETYPE_INT64: scalar = "int64_t", prefix = "i64"; break;
            case SPVC_BASETYPE_UINT64: scalar = "uint64_t", prefix = "u64"; break;
            case SPVC_BASETYPE_FP16: scalar = "float16_t", prefix = "f16"; break;
            case SPVC_BASETYPE_FP32: scalar = "float", prefix = ""; break;
            case SPVC_BASETYPE_FP64: scalar = "double", prefix = "d"; break;
            default: break;
        }
        const unsigned rows = spvc_type_get_vector_size(t), columns = spvc_type_get_columns(t);
        if (columns > 1)
            out = std::string(prefix) + "mat" + std::to_string(columns) +
                  (rows == columns ? "" : "x" + std::to_string(rows));
        else if (rows > 1)
            out = std::string(prefix) + "vec" + std::to_string(rows);
        else
            out = scalar;
    }
    // SPIR-V lists the dimensions innermost first; GLSL writes the outermost first.
    for (unsigned d = spvc_type_get_num_array_dimensions(t); d-- > 0;)
        out += spvc_type_array_dimension_is_literal(t, d) ? "[" + std::to_string(spvc_type_get_array_dimension(t, d)) + "]"
                                                          : "[?]";
    return out;
}

std::vector<InterfaceVariable> stageVariables(spvc_compiler comp, spvc_resources res, spvc_resource_type type) {
    const spvc_reflected_resource* list = nullptr;
    size_t n = 0;
    spvc_resources_get_resource_list_for_type(res, type, &list, &n);
    std::vector<InterfaceVariable> out;
    for (size_t i = 0; i < n; ++i) {
        InterfaceVariable v;
        v.location = spvc_compiler_get_decoration(comp, list[i].id, SpvDecorationLocation);
        v.component = spvc_compiler_get_decoration(comp, list[i].id, SpvDecorationComponent);
        v.type = typeName(comp, spvc_compiler_get_type_handle(comp, list[i].type_id));
        const char* varName = spvc_compiler_get_name(comp, list[i].id);
        v.name = varName && *varName ? varName : (list[i].name ? list[i].name : "");
        out.push_back(std::move(v));
    }
    std::sort(out.begin(), out.end(), [](const InterfaceVariable& a, const InterfaceVariable& b) {
        return std::pair(a.location, a.component) < std::pair(b.location, b.component);
    });
    return out;
}

std::string describe(const InterfaceVariable& v) {
    return "location " + std::to_string(v.location) + (v.component ? " component " + std::to_string(v.component) : "") +
           " " + v.type + " '" + v.name + "'";
}

}  // namespace

const Binding* Reflection::find(uint32_t set, uint32_t binding) const {
    for (const Binding& b : bindings)
        if (b.set == set && b.binding == binding) return &b;
    return nullptr;
}

uint32_t Reflection::setCount() const {
    uint32_t n = 0;
    for (const Binding& b : bindings) n = std::max(n, b.set + 1);
    return n;
}

const char* descriptorTypeName(VkDescriptorType type) {
    switch (type) {
        case VK_DESCRIPTOR_TYPE_SAMPLER: return "sampler";
        case VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER: return "combined image sampler";
        case VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE: return "sampled image";
        case VK_DESCRIPTOR_TYPE_STORAGE_IMAGE: return "storage image";
        case VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER: return "uniform texel buffer";
        case VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER: return "storage texel buffer";
        case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER: return "uniform buffer";
        case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER: return "storage buffer";
        case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC: return "dynamic uniform buffer";
        case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC: return "dynamic storage buffer";
        case VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT: return "input attachment";
        case VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR: return "acceleration structure";
        default: return "unknown descriptor";
    }
}

Result<Reflection> reflect(std::span<const uint32_t> spirv, std::string_view nameView) {
    const std::string name(nameView.empty() ? "<spirv>" : nameView);
    if (spirv.size() < 5 || spirv[0] != 0x07230203u)
        return fail("%s: not a SPIR-V module (%zu words, no magic number)", name.c_str(), spirv.size());

    Context c;
    spvc_parsed_ir ir = nullptr;
    spvc_compiler comp = nullptr;
    spvc_resources res = nullptr;
    if (spvc_context_parse_spirv(c.ctx, spirv.data(), spirv.size(), &ir) != SPVC_SUCCESS ||
        spvc_context_create_compiler(c.ctx, SPVC_BACKEND_NONE, ir, SPVC_CAPTURE_MODE_TAKE_OWNERSHIP, &comp) !=
            SPVC_SUCCESS ||
        spvc_compiler_create_shader_resources(comp, &res) != SPVC_SUCCESS)
        return fail("%s: SPIR-V reflection failed: %s", name.c_str(), c.lastError.c_str());

    Reflection out;
    out.source = name;
    const SpvExecutionModel model = spvc_compiler_get_execution_model(comp);
    out.stages = stageOf(model);
    if (!out.stages) return fail("%s: unsupported execution model %d", name.c_str(), int(model));

    struct Kind {
        spvc_resource_type resource;
        VkDescriptorType type;
    };
    static const Kind kinds[] = {
        {SPVC_RESOURCE_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER},
        {SPVC_RESOURCE_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
        {SPVC_RESOURCE_TYPE_STORAGE_IMAGE, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE},
        {SPVC_RESOURCE_TYPE_SAMPLED_IMAGE, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER},
        {SPVC_RESOURCE_TYPE_SEPARATE_IMAGE, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE},
        {SPVC_RESOURCE_TYPE_SEPARATE_SAMPLERS, VK_DESCRIPTOR_TYPE_SAMPLER},
        {SPVC_RESOURCE_TYPE_SUBPASS_INPUT, VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT},
        {SPVC_RESOURCE_TYPE_ACCELERATION_STRUCTURE, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR},
    };
    for (const Kind& kind : kinds) {
        const spvc_reflected_resource* list = nullptr;
        size_t n = 0;
        spvc_resources_get_resource_list_for_type(res, kind.resource, &list, &n);
        for (size_t i = 0; i < n; ++i) {
            const spvc_reflected_resource& r = list[i];
            Binding b;
            const char* varName = spvc_compiler_get_name(comp, r.id);
            b.name = varName && *varName ? varName : (r.name ? r.name : "");
            b.set = spvc_compiler_get_decoration(comp, r.id, SpvDecorationDescriptorSet);
            b.binding = spvc_compiler_get_decoration(comp, r.id, SpvDecorationBinding);
            b.stages = out.stages;
            b.type = kind.type;
            // Buffer-dimensioned images are texel buffers in Vulkan (samplerBuffer, imageBuffer, textureBuffer).
            const spvc_type base = spvc_compiler_get_type_handle(comp, r.base_type_id);
            const spvc_basetype bt = spvc_type_get_basetype(base);
            if ((bt == SPVC_BASETYPE_IMAGE || bt == SPVC_BASETYPE_SAMPLED_IMAGE) &&
                spvc_type_get_image_dimension(base) == SpvDimBuffer)
                b.type = kind.type == VK_DESCRIPTOR_TYPE_STORAGE_IMAGE ? VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER
                                                                       : VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
            auto count = arrayCount(spvc_compiler_get_type_handle(comp, r.type_id), name + ": '" + b.name + "'");
            if (!count) return std::move(count).takeError();
            b.count = count->first;
            b.runtimeArray = count->second;
            if (const Binding* dup = out.find(b.set, b.binding))
                return fail("%s: set %u binding %u is used by both '%s' and '%s'", name.c_str(), b.set, b.binding,
                            dup->name.c_str(), b.name.c_str());
            out.bindings.push_back(std::move(b));
        }
    }
    std::sort(out.bindings.begin(), out.bindings.end(),
              [](const Binding& a, const Binding& b) { return std::pair(a.set, a.binding) < std::pair(b.set, b.binding); });

    // Push constants: at most one block per stage (a Vulkan rule glslang enforces).
    const spvc_reflected_resource* pcs = nullptr;
    size_t pcCount = 0;
    spvc_resources_get_resource_list_for_type(res, SPVC_RESOURCE_TYPE_PUSH_CONSTANT, &pcs, &pcCount);
    if (pcCount > 0) {
        const spvc_type block = spvc_compiler_get_type_handle(comp, pcs[0].base_type_id);
        size_t end = 0;
        if (spvc_compiler_get_declared_struct_size(comp, block, &end) != SPVC_SUCCESS)
            return fail("%s: cannot size the push-constant block: %s", name.c_str(), c.lastError.c_str());
        unsigned first = static_cast<unsigned>(end);
        for (unsigned m = 0; m < spvc_type_get_num_member_types(block); ++m) {
            unsigned off = 0;
            if (spvc_compiler_type_struct_member_offset(comp, block, m, &off) == SPVC_SUCCESS) first = std::min(first, off);
        }
        out.pushConstants = {first, static_cast<uint32_t>(end) - first, out.stages};
    }

    if (model == SpvExecutionModelGLCompute) {
        spvc_specialization_constant spec[3];
        spvc_compiler_get_work_group_size_specialization_constants(comp, &spec[0], &spec[1], &spec[2]);
        for (unsigned i = 0; i < 3; ++i) {
            if (spec[i].id != 0) {  // local_size_*_id: report the constant's default value
                spvc_constant k = spvc_compiler_get_constant_handle(comp, spec[i].id);
                out.localSize[i] = k ? spvc_constant_get_scalar_u32(k, 0, 0) : 0;
            } else {
                out.localSize[i] = spvc_compiler_get_execution_mode_argument_by_index(comp, SpvExecutionModeLocalSize, i);
            }
        }
    }

    if (model == SpvExecutionModelVertex || model == SpvExecutionModelFragment) {
        out.stageInputs = stageVariables(comp, res, SPVC_RESOURCE_TYPE_STAGE_INPUT);
        out.stageOutputs = stageVariables(comp, res, SPVC_RESOURCE_TYPE_STAGE_OUTPUT);
    }

    if (model == SpvExecutionModelVertex) {
        const spvc_reflected_resource* ins = nullptr;
        size_t n = 0;
        spvc_resources_get_resource_list_for_type(res, SPVC_RESOURCE_TYPE_STAGE_INPUT, &ins, &n);
        for (size_t i = 0; i < n; ++i) {
            const spvc_type t = spvc_compiler_get_type_handle(comp, ins[i].type_id);
            const std::string inName = ins[i].name ? ins[i].name : "";
            if (spvc_type_get_num_array_dimensions(t) > 0)
                return fail("%s: vertex input '%s' is an array (not supported)", name.c_str(), inName.c_str());
            const VkFormat format = vertexFormat(spvc_type_get_basetype(t), spvc_type_get_bit_width(t),
                                                 spvc_type_get_vector_size(t));
            if (format == VK_FORMAT_UNDEFINED)
                return fail("%s: vertex input '%s' has a type with no vertex format", name.c_str(), inName.c_str());
            const uint32_t location = spvc_compiler_get_decoration(comp, ins[i].id, SpvDecorationLocation);
            for (unsigned col = 0; col < std::max(1u, spvc_type_get_columns(t)); ++col)
                out.vertexInputs.push_back({location + col, format, inName});
        }
        std::sort(out.vertexInputs.begin(), out.vertexInputs.end(),
                  [](const VertexInput& a, const VertexInput& b) { return a.location < b.location; });
    }
    return out;
}

Result<Reflection> merge(std::span<const Reflection> stages) {
    if (stages.empty()) return fail("merge: no shader stages given");
    Reflection out;
    std::map<std::pair<uint32_t, uint32_t>, std::pair<Binding, const Reflection*>> bindings;
    uint32_t pcBegin = UINT32_MAX, pcEnd = 0;
    const Reflection* compute = nullptr;
    const Reflection* vertex = nullptr;
    const Reflection* fragment = nullptr;
    for (const Reflection& s : stages) {
        if (s.stages & out.stages)
            return fail("merge: %s and another shader in '%s' have the same stage", s.source.c_str(),
                        out.source.c_str());
        out.source += (out.source.empty() ? "" : "+") + s.source;
        out.stages |= s.stages;
        for (const Binding& b : s.bindings) {
            auto [it, fresh] = bindings.try_emplace({b.set, b.binding}, b, &s);
            if (fresh) continue;
            Binding& have = it->second.first;
            if (have.type != b.type || have.count != b.count || have.runtimeArray != b.runtimeArray) {
                auto describe = [](const Binding& x) {
                    return std::string(descriptorTypeName(x.type)) +
                           (x.runtimeArray ? "[]" : x.count == 1 ? "" : "[" + std::to_string(x.count) + "]") +
                           " '" + x.name + "'";
                };
                return fail("set %u binding %u: %s in %s conflicts with %s in %s", b.set, b.binding,
                            describe(have).c_str(), it->second.second->source.c_str(), describe(b).c_str(),
                            s.source.c_str());
            }
            have.stages |= b.stages;
        }
        if (s.pushConstants.size > 0) {
            pcBegin = std::min(pcBegin, s.pushConstants.offset);
            pcEnd = std::max(pcEnd, s.pushConstants.offset + s.pushConstants.size);
            out.pushConstants.stages |= s.pushConstants.stages;
        }
        if (s.stages & VK_SHADER_STAGE_COMPUTE_BIT) compute = &s;
        if (s.stages & VK_SHADER_STAGE_VERTEX_BIT) vertex = &s;
        if (s.stages & VK_SHADER_STAGE_FRAGMENT_BIT) fragment = &s;
    }
    if (vertex && fragment)
        for (const InterfaceVariable& in : fragment->stageInputs) {
            const InterfaceVariable* produced = nullptr;
            for (const InterfaceVariable& o : vertex->stageOutputs)
                if (o.location == in.location && o.component == in.component) produced = &o;
            if (!produced) {
                std::string outputs;
                for (const InterfaceVariable& o : vertex->stageOutputs) outputs += (outputs.empty() ? "" : ", ") + describe(o);
                return fail("%s: input %s is not an output of %s (its outputs: %s)", fragment->source.c_str(),
                            describe(in).c_str(), vertex->source.c_str(), outputs.empty() ? "none" : outputs.c_str());
            }
            if (produced->type != in.type)
                return fail("%s: input %s is %s %s in %s", fragment->source.c_str(), describe(in).c_str(),
                            produced->type.c_str(), ("'" + produced->name + "'").c_str(), vertex->source.c_str());
        }
    for (auto& [key, entry] : bindings) out.bindings.push_back(std::move(entry.first));
    if (pcEnd > 0) {
        out.pushConstants.offset = pcBegin;
        out.pushConstants.size = pcEnd - pcBegin;
    }
    if (compute) out.localSize = compute->localSize;
    if (vertex) out.vertexInputs = vertex->vertexInputs;
    return out;
}

}  // namespace prism::shader
