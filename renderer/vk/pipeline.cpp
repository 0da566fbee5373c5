#include "vk/pipeline.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>

#include "vk/check.h"
#include "vk/context.h"
#include "vk/resources.h"

namespace prism::vk {

// --- Pipeline object --------------------------------------------------------------------------------------------

Pipeline& Pipeline::operator=(Pipeline&& o) noexcept {
    if (this != &o) {
        reset();
        ctx_ = std::exchange(o.ctx_, nullptr);
        pipeline_ = std::exchange(o.pipeline_, VK_NULL_HANDLE);
        layout_ = std::exchange(o.layout_, VK_NULL_HANDLE);
        setLayouts_ = std::move(o.setLayouts_);
        o.setLayouts_.clear();
        bindPoint_ = o.bindPoint_;
        reflection_ = std::move(o.reflection_);
    }
    return *this;
}

void Pipeline::reset() {
    if (!ctx_) return;
    VkDevice d = ctx_->device();
    if (pipeline_) vkDestroyPipeline(d, pipeline_, nullptr);
    if (layout_) vkDestroyPipelineLayout(d, layout_, nullptr);
    for (VkDescriptorSetLayout s : setLayouts_) vkDestroyDescriptorSetLayout(d, s, nullptr);
    setLayouts_.clear();
    pipeline_ = VK_NULL_HANDLE;
    layout_ = VK_NULL_HANDLE;
    ctx_ = nullptr;
}

void Pipeline::bind(VkCommandBuffer cmd) const { vkCmdBindPipeline(cmd, bindPoint_, pipeline_); }

void Pipeline::pushConstants(VkCommandBuffer cmd, const void* data, uint32_t size) const {
    const auto& pc = reflection_.pushConstants;
    if (size != pc.size) {
        std::fprintf(stderr, "%s: push constants of %u bytes, the shader declares %u\n", reflection_.source.c_str(),
                     size, pc.size);
        std::abort();
    }
    vkCmdPushConstants(cmd, layout_, pc.stages, pc.offset, size, data);
}

// --- Layout from reflection -------------------------------------------------------------------------------------

namespace {

std::string describeBinding(VkDescriptorType type, uint32_t count, bool runtime = false) {
    return std::string(shader::descriptorTypeName(type)) +
           (runtime ? "[]" : count == 1 ? "" : "[" + std::to_string(count) + "]");
}

}  // namespace

// Creates the set layouts (set 0 as a push-descriptor set) and the pipeline layout for a reflection.
struct PipelineBuilder {
    // What makeLayout cannot lay out.
    static Status checkLayout(const shader::Reflection& r) {
        for (const shader::Binding& b : r.bindings)
            if (b.runtimeArray)
                return fail("%s: runtime-sized descriptor array '%s' is not supported in pipeline layouts yet",
                            r.source.c_str(), b.name.c_str());
        return {};
    }

    // One stage (`stage`, labelled by its file) against what the caller binds, or without PipelineBinds, its
    // push constants against the device's limit. `pipeline` names the pipeline in the errors.
    static Status checkStage(const Context& ctx, const shader::Reflection& stage, const std::optional<PipelineBinds>& binds,
                             const char* pipeline) {
        const uint32_t limit = ctx.properties().limits.maxPushConstantsSize;
        const shader::PushConstants& pc = stage.pushConstants;
        const uint32_t end = pc.offset + pc.size;
        if (!binds) {
            if (pc.size > 0 && end > limit)
                return fail("%s: the push-constant block ends at byte %u, past the device's limit of %u bytes",
                            stage.source.c_str(), end, limit);
            return {};
        }
        if (binds->pushConstantSize > limit)
            return fail("%s: the %s pipeline pushes %u bytes of push constants, past the device's limit of %u",
                        stage.source.c_str(), pipeline, binds->pushConstantSize, limit);
        if (pc.size > 0 && end > binds->pushConstantSize) {
            if (binds->pushConstantSize == 0)
                return fail("%s: declares a push-constant block (%u bytes); the %s pipeline pushes none",
                            stage.source.c_str(), pc.size, pipeline);
            return fail("%s: the push-constant block ends at byte %u; the %s pipeline pushes %u bytes", stage.source.c_str(),
                        end, pipeline, binds->pushConstantSize);
        }
        for (const shader::Binding& b : stage.bindings) {
            const PipelineBinds::Binding* have = nullptr;
            if (b.set == 0)
                for (const PipelineBinds::Binding& x : binds->bindings)
                    if (x.binding == b.binding) have = &x;
            if (!have) {
                std::string list;
                for (const PipelineBinds::Binding& x : binds->bindings)
                    list += (list.empty() ? "" : ", ") + std::to_string(x.binding) + " " + describeBinding(x.type, x.count);
                return fail("%s: '%s' (%s) at set %u binding %u is not bound by the %s pipeline (it binds set 0: %s)",
                            stage.source.c_str(), b.name.c_str(), describeBinding(b.type, b.count, b.runtimeArray).c_str(),
                            b.set, b.binding, pipeline, list.empty() ? "nothing" : list.c_str());
            }
            if (have->type != b.type || have->count != b.count || b.runtimeArray)
                return fail("%s: '%s' at set %u binding %u is a %s; the %s pipeline binds a %s there", stage.source.c_str(),
                            b.name.c_str(), b.set, b.binding, describeBinding(b.type, b.count, b.runtimeArray).c_str(),
                            pipeline, describeBinding(have->type, have->count).c_str());
        }
        return {};
    }

    // A checked reflection's layout becomes the caller's: its bindings (every stage of the pipeline may read each)
    // and push-constant bytes.
    static void applyBinds(shader::Reflection& r, const PipelineBinds& binds) {
        std::vector<shader::Binding> bindings;
        for (const PipelineBinds::Binding& x : binds.bindings) {
            shader::Binding b;
            b.binding = x.binding;
            b.type = x.type;
            b.count = x.count;
            b.stages = r.stages;
            if (const shader::Binding* declared = r.find(0, x.binding)) b.name = declared->name;
            bindings.push_back(std::move(b));
        }
        std::sort(bindings.begin(), bindings.end(),
                  [](const shader::Binding& a, const shader::Binding& b) { return a.binding < b.binding; });
        r.bindings = std::move(bindings);
        r.pushConstants = {0, binds.pushConstantSize, binds.pushConstantSize ? r.stages : 0u};
    }

    // Set layouts and pipeline layout of a reflection that passed checkLayout.
    static void makeLayout(Context& ctx, Pipeline& p) {
        const shader::Reflection& r = p.reflection_;
        for (uint32_t set = 0; set < r.setCount(); ++set) {
            std::vector<VkDescriptorSetLayoutBinding> bindings;
            for (const shader::Binding& b : r.bindings) {
                if (b.set != set) continue;
                bindings.push_back({b.binding, b.type, b.count, b.stages, nullptr});
            }
            VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
            info.flags = set == 0 ? VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR : 0;
            info.bindingCount = uint32_t(bindings.size());
            info.pBindings = bindings.data();
            VkDescriptorSetLayout layout;
            VK_CHECK(vkCreateDescriptorSetLayout(ctx.device(), &info, nullptr, &layout));
            p.setLayouts_.push_back(layout);
        }
        VkPushConstantRange range{r.pushConstants.stages, r.pushConstants.offset, r.pushConstants.size};
        VkPipelineLayoutCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
        info.setLayoutCount = uint32_t(p.setLayouts_.size());
        info.pSetLayouts = p.setLayouts_.data();
        info.pushConstantRangeCount = r.pushConstants.size ? 1 : 0;
        info.pPushConstantRanges = &range;
        VK_CHECK(vkCreatePipelineLayout(ctx.device(), &info, nullptr, &p.layout_));
    }

    static VkShaderModule module(Context& ctx, std::span<const uint32_t> spirv) {
        VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
        info.codeSize = spirv.size_bytes();
        info.pCode = spirv.data();
        VkShaderModule m;
        VK_CHECK(vkCreateShaderModule(ctx.device(), &info, nullptr, &m));
        return m;
    }

    static Result<shader::Reflection> reflectCompute(const Context& ctx, const ComputePipelineDesc& d);
    static Result<shader::Reflection> reflectGraphics(const Context& ctx, const GraphicsPipelineDesc& d);
    static Result<Pipeline> compute(Context& ctx, const ComputePipelineDesc& d);
    static Result<Pipeline> graphics(Context& ctx, const GraphicsPipelineDesc& d);
};

namespace {

// constant_id i takes constants[i]; nothing when empty (the shader's defaults).
struct Specialization {
    std::vector<VkSpecializationMapEntry> entries;
    VkSpecializationInfo info{};
    explicit Specialization(std::span<const uint32_t> constants) {
        for (uint32_t i = 0; i < constants.size(); ++i)
            entries.push_back({i, uint32_t(i * sizeof(uint32_t)), sizeof(uint32_t)});
        info = {uint32_t(entries.size()), entries.data(), constants.size_bytes(), constants.data()};
    }
    const VkSpecializationInfo* get() const { return entries.empty() ? nullptr : &info; }
};

}  // namespace

Result<shader::Reflection> PipelineBuilder::reflectCompute(const Context& ctx, const ComputePipelineDesc& d) {
    const std::string name = d.name ? d.name : "compute";
    auto reflected = shader::reflect(d.spirv, d.file.empty() ? name : d.file);
    if (!reflected) return std::move(reflected).takeError();
    if (!(reflected->stages & VK_SHADER_STAGE_COMPUTE_BIT))
        return fail("%s: not a compute shader", reflected->source.c_str());
    PRISM_TRY(checkLayout(*reflected));
    PRISM_TRY(checkStage(ctx, *reflected, d.binds, name.c_str()));
    if (d.binds) applyBinds(*reflected, *d.binds);
    return std::move(*reflected);
}

Status checkComputePipeline(const Context& ctx, const ComputePipelineDesc& desc) {
    auto r = PipelineBuilder::reflectCompute(ctx, desc);
    if (!r) return std::move(r).takeError();
    return {};
}

Status checkGraphicsPipeline(const Context& ctx, const GraphicsPipelineDesc& desc) {
    auto r = PipelineBuilder::reflectGraphics(ctx, desc);
    if (!r) return std::move(r).takeError();
    return {};
}

Result<Pipeline> PipelineBuilder::compute(Context& ctx, const ComputePipelineDesc& d) {
    auto reflected = reflectCompute(ctx, d);
    if (!reflected) return std::move(reflected).takeError();
    Pipeline p;
    p.ctx_ = &ctx;
    p.bindPoint_ = VK_PIPELINE_BIND_POINT_COMPUTE;
    p.reflection_ = std::move(*reflected);
    p.checkedBinds_ = d.binds.has_value();
    makeLayout(ctx, p);
    VkShaderModule m = module(ctx, d.spirv);
    const Specialization spec(d.constants);
    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, m, "main",
                  spec.get()};
    info.layout = p.layout_;
    VkResult res = vkCreateComputePipelines(ctx.device(), ctx.pipelineCache(), 1, &info, nullptr, &p.pipeline_);
    vkDestroyShaderModule(ctx.device(), m, nullptr);
    VK_CHECK(res);
    ctx.setName(p.pipeline_, VK_OBJECT_TYPE_PIPELINE, d.name);
    return p;
}

Result<Pipeline> createComputePipeline(Context& ctx, const ComputePipelineDesc& desc) {
    return PipelineBuilder::compute(ctx, desc);
}

Result<Pipeline> createComputePipeline(Context& ctx, std::span<const uint32_t> spirv, const char* name,
                                       std::span<const uint32_t> constants) {
    ComputePipelineDesc d;
    d.spirv = spirv;
    d.name = name;
    d.constants.assign(constants.begin(), constants.end());
    return PipelineBuilder::compute(ctx, d);
}

Result<shader::Reflection> PipelineBuilder::reflectGraphics(const Context& ctx, const GraphicsPipelineDesc& d) {
    const std::string name = d.name ? d.name : "graphics";
    auto vs = shader::reflect(d.vertex, d.vertexFile.empty() ? name + ".vert" : d.vertexFile);
    if (!vs) return std::move(vs).takeError();
    auto fs = shader::reflect(d.fragment, d.fragmentFile.empty() ? name + ".frag" : d.fragmentFile);
    if (!fs) return std::move(fs).takeError();
    if (!(vs->stages & VK_SHADER_STAGE_VERTEX_BIT)) return fail("%s: not a vertex shader", vs->source.c_str());
    if (!(fs->stages & VK_SHADER_STAGE_FRAGMENT_BIT)) return fail("%s: not a fragment shader", fs->source.c_str());
    for (const shader::VertexInput& in : vs->vertexInputs) {
        bool found = false;
        for (auto& a : d.vertexAttributes) found |= a.location == in.location;
        if (!found) return fail("%s: vertex input '%s' at location %u has no attribute", vs->source.c_str(), in.name.c_str(),
                                in.location);
    }
    for (const shader::Reflection* s : {&*vs, &*fs}) PRISM_TRY(checkStage(ctx, *s, d.binds, name.c_str()));
    const shader::Reflection stages[] = {*vs, *fs};
    auto merged = shader::merge(stages);
    if (!merged) return std::move(merged).takeError();
    PRISM_TRY(checkLayout(*merged));
    if (d.binds) applyBinds(*merged, *d.binds);
    return std::move(*merged);
}

Result<Pipeline> PipelineBuilder::graphics(Context& ctx, const GraphicsPipelineDesc& d) {
    auto merged = reflectGraphics(ctx, d);
    if (!merged) return std::move(merged).takeError();

    Pipeline p;
    p.ctx_ = &ctx;
    p.bindPoint_ = VK_PIPELINE_BIND_POINT_GRAPHICS;
    p.reflection_ = std::move(*merged);
    p.checkedBinds_ = d.binds.has_value();
    makeLayout(ctx, p);

    VkShaderModule vm = module(ctx, d.vertex), fm = module(ctx, d.fragment);
    const Specialization spec(d.fragmentConstants);
    VkPipelineShaderStageCreateInfo shaderStages[2] = {
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, vm, "main", nullptr},
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, fm, "main",
         spec.get()},
    };
    VkPipelineVertexInputStateCreateInfo vertexInput{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    vertexInput.vertexBindingDescriptionCount = uint32_t(d.vertexBindings.size());
    vertexInput.pVertexBindingDescriptions = d.vertexBindings.data();
    // Only the attributes the shader reads: one vertex layout serves pipelines that read subsets of it (the
    // shadow pass reads positions and uvs only), without "attribute not consumed" warnings.
    std::vector<VkVertexInputAttributeDescription> attributes;
    for (const auto& a : d.vertexAttributes)
        for (const shader::VertexInput& in : p.reflection_.vertexInputs)
            if (in.location == a.location) attributes.push_back(a);
    vertexInput.vertexAttributeDescriptionCount = uint32_t(attributes.size());
    vertexInput.pVertexAttributeDescriptions = attributes.data();
    VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    assembly.topology = d.topology;
    VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    viewport.viewportCount = 1;
    viewport.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    raster.polygonMode = d.polygonMode;
    raster.cullMode = d.cullMode;
    raster.frontFace = d.frontFace;
    raster.depthBiasEnable = d.depthBias;
    raster.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    multisample.rasterizationSamples = d.samples;
    multisample.alphaToCoverageEnable = d.alphaToCoverage;
    VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    depth.depthTestEnable = d.depthTest;
    depth.depthWriteEnable = d.depthWrite;
    depth.depthCompareOp = d.depthCompare;

    std::vector<VkPipelineColorBlendAttachmentState> blends(d.colorFormats.size());
    for (auto& b : blends) {
        b.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT |
                           VK_COLOR_COMPONENT_A_BIT;
        b.blendEnable = d.blend != BlendMode::None;
        b.colorBlendOp = b.alphaBlendOp = VK_BLEND_OP_ADD;
        switch (d.blend) {
            case BlendMode::None: break;
            case BlendMode::PremultipliedAlpha:
                b.srcColorBlendFactor = VK_BLEND_FACTOR_ONE;
                b.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
                b.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
                b.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
                break;
            case BlendMode::Alpha:
                b.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
                b.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
                b.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
                b.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
                break;
            case BlendMode::Additive:
                b.srcColorBlendFactor = b.dstColorBlendFactor = VK_BLEND_FACTOR_ONE;
                b.srcAlphaBlendFactor = b.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
                break;
        }
    }
    VkPipelineColorBlendStateCreateInfo blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    blend.attachmentCount = uint32_t(blends.size());
    blend.pAttachments = blends.data();

    std::vector<VkDynamicState> dynamic = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    if (d.depthBias) dynamic.push_back(VK_DYNAMIC_STATE_DEPTH_BIAS);
    if (d.dynamicCulling) {
        dynamic.push_back(VK_DYNAMIC_STATE_CULL_MODE);
        dynamic.push_back(VK_DYNAMIC_STATE_FRONT_FACE);
    }
    VkPipelineDynamicStateCreateInfo dynamicState{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dynamicState.dynamicStateCount = uint32_t(dynamic.size());
    dynamicState.pDynamicStates = dynamic.data();

    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = uint32_t(d.colorFormats.size());
    rendering.pColorAttachmentFormats = d.colorFormats.data();
    rendering.depthAttachmentFormat = d.depthFormat;

    VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &rendering};
    info.stageCount = 2;
    info.pStages = shaderStages;
    info.pVertexInputState = &vertexInput;
    info.pInputAssemblyState = &assembly;
    info.pViewportState = &viewport;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    info.pDepthStencilState = &depth;
    info.pColorBlendState = &blend;
    info.pDynamicState = &dynamicState;
    info.layout = p.layout_;
    VkResult res = vkCreateGraphicsPipelines(ctx.device(), ctx.pipelineCache(), 1, &info, nullptr, &p.pipeline_);
    vkDestroyShaderModule(ctx.device(), vm, nullptr);
    vkDestroyShaderModule(ctx.device(), fm, nullptr);
    VK_CHECK(res);
    ctx.setName(p.pipeline_, VK_OBJECT_TYPE_PIPELINE, d.name);
    return p;
}

Result<Pipeline> createGraphicsPipeline(Context& ctx, const GraphicsPipelineDesc& desc) {
    return PipelineBuilder::graphics(ctx, desc);
}

// --- Push descriptors -------------------------------------------------------------------------------------------

Descriptors::Descriptors(const Pipeline& pipeline, uint32_t set) : pipeline_(pipeline), set_(set) {}

const shader::Binding& Descriptors::lookup(uint32_t binding) const {
    const shader::Binding* b = pipeline_.reflection().find(set_, binding);
    if (!b) {
        std::fprintf(stderr, "%s: no descriptor at set %u binding %u\n", pipeline_.reflection().source.c_str(), set_,
                     binding);
        std::abort();
    }
    return *b;
}

VkWriteDescriptorSet& Descriptors::write(uint32_t binding, uint32_t count) {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstBinding = binding;
    w.descriptorCount = count;
    w.descriptorType = lookup(binding).type;
    return writes_.emplace_back(w);
}

Descriptors& Descriptors::buffer(uint32_t binding, const Buffer& buffer, VkDeviceSize offset, VkDeviceSize range) {
    bufferInfos_.push_back(std::make_unique<VkDescriptorBufferInfo>(VkDescriptorBufferInfo{buffer.handle(), offset, range}));
    write(binding, 1).pBufferInfo = bufferInfos_.back().get();
    return *this;
}

Descriptors& Descriptors::image(uint32_t binding, VkImageView view, VkImageLayout layout, VkSampler sampler) {
    const VkDescriptorImageInfo info{sampler, view, layout};
    return images(binding, std::span(&info, 1));
}

Descriptors& Descriptors::images(uint32_t binding, std::span<const VkDescriptorImageInfo> infos) {
    imageInfos_.emplace_back(infos.begin(), infos.end());
    write(binding, uint32_t(infos.size())).pImageInfo = imageInfos_.back().data();
    return *this;
}

Descriptors& Descriptors::texelBuffer(uint32_t binding, VkBufferView view) {
    texelViews_.push_back(std::make_unique<VkBufferView>(view));
    write(binding, 1).pTexelBufferView = texelViews_.back().get();
    return *this;
}

void Descriptors::push(VkCommandBuffer cmd) const {
    if (pipeline_.checkedBinds_ && set_ == 0)
        for (const shader::Binding& b : pipeline_.reflection().bindings) {
            uint32_t written = 0;
            for (const VkWriteDescriptorSet& w : writes_)
                if (w.dstBinding == b.binding) written += w.descriptorCount;
            if (written != b.count) {
                std::fprintf(stderr, "%s: set 0 binding %u: %u of its %u descriptors written\n",
                             pipeline_.reflection().source.c_str(), b.binding, written, b.count);
                std::abort();
            }
        }
    pipeline_.ctx()->cmdPushDescriptorSet(cmd, pipeline_.bindPoint(), pipeline_.layout(), set_, uint32_t(writes_.size()), writes_.data());
}

}  // namespace prism::vk
