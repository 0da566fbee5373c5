#include "vk/context.h"

#include <dlfcn.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <set>
#include <string>

#include "config.h"
#include "core/log.h"
#include "vk/check.h"
#include "vk/memory.h"
#include "vk/pipeline_cache.h"

namespace prism::vk {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

std::atomic<uint64_t> g_validationMessages{0};

// The loader's own messages (about the environment, such as "env var 'VK_INSTANCE_LAYERS' defined and adding
// layers ...") are no validation messages: each is printed once, though the loader repeats it for the
// instance and the device, and none counts against a test.
bool isLoaderMessage(const VkDebugUtilsMessengerCallbackDataEXT* data) {
    return data && data->pMessageIdName && !std::strcmp(data->pMessageIdName, "Loader Message");
}

bool firstTime(const char* text) {
    static std::mutex m;
    static std::set<std::string> seen;
    std::lock_guard<std::mutex> lock(m);
    return seen.insert(text).second;
}

VKAPI_ATTR VkBool32 VKAPI_CALL onDebugMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
    const char* text = data && data->pMessage ? data->pMessage : "(no message)";
    if (isLoaderMessage(data)) {
        if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT && firstTime(text))
            log::write(log::Level::Warn, "vulkan loader: %s", text);
        else
            PRISM_DEBUG("vulkan loader: %s", text);
    } else if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
        g_validationMessages.fetch_add(1);
        const bool error = severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        log::write(error ? log::Level::Error : log::Level::Warn, "vulkan validation: %s", text);
    } else {
        PRISM_DEBUG("vulkan: %s", text);
    }
    return VK_FALSE;  // never abort the call: the message is the failure
}

VkDebugUtilsMessengerCreateInfoEXT messengerInfo() {
    VkDebugUtilsMessengerCreateInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_VERBOSE_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_INFO_BIT_EXT |
                           VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    info.pfnUserCallback = onDebugMessage;
    return info;
}

bool hasLayer(const char* name) {
    uint32_t n = 0;
    vkEnumerateInstanceLayerProperties(&n, nullptr);
    std::vector<VkLayerProperties> layers(n);
    vkEnumerateInstanceLayerProperties(&n, layers.data());
    return std::any_of(layers.begin(), layers.end(), [&](auto& l) { return !std::strcmp(l.layerName, name); });
}

bool hasInstanceExtension(const char* name) {
    uint32_t n = 0;
    vkEnumerateInstanceExtensionProperties(nullptr, &n, nullptr);
    std::vector<VkExtensionProperties> exts(n);
    vkEnumerateInstanceExtensionProperties(nullptr, &n, exts.data());
    return std::any_of(exts.begin(), exts.end(), [&](auto& e) { return !std::strcmp(e.extensionName, name); });
}

struct Instance {
    VkInstance instance = VK_NULL_HANDLE;
    bool debugUtils = false;
};

Result<Instance> createInstance(bool validation, bool syncValidation, const std::vector<const char*>& extraExtensions) {
    uint32_t loaderVersion = VK_API_VERSION_1_0;
    vkEnumerateInstanceVersion(&loaderVersion);
    if (loaderVersion < VK_API_VERSION_1_3)
        return fail("the Vulkan loader supports only %s; Prism needs 1.3", versionString(loaderVersion).c_str());

    std::vector<const char*> layers, extensions = extraExtensions;
    Instance out;
    if (validation) {
        if (!hasLayer(kValidationLayer))
            return fail("validation requested but %s is not installed (Debian: vulkan-validationlayers)",
                        kValidationLayer);
        layers.push_back(kValidationLayer);
    }
    if (validation && hasInstanceExtension(VK_EXT_DEBUG_UTILS_EXTENSION_NAME)) {
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        out.debugUtils = true;
    }

    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "prism";
    app.pEngineName = "prism";
    app.apiVersion = VK_API_VERSION_1_3;

    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pApplicationInfo = &app;
    info.enabledLayerCount = uint32_t(layers.size());
    info.ppEnabledLayerNames = layers.data();
    info.enabledExtensionCount = uint32_t(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();

    // Messages during vkCreateInstance/vkDestroyInstance reach the callback through pNext.
    VkDebugUtilsMessengerCreateInfoEXT dbg = messengerInfo();
    VkValidationFeatureEnableEXT syncFeature = VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = &syncFeature;
    if (out.debugUtils) {
        info.pNext = &dbg;
        if (syncValidation) dbg.pNext = &features;
    }

    VkResult r = vkCreateInstance(&info, nullptr, &out.instance);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
        return fail("no Vulkan driver found (install mesa-vulkan-drivers for the lavapipe CPU device)");
    if (r != VK_SUCCESS) return fail("vkCreateInstance failed: %s", resultString(r));
    return out;
}

// Required features: Vulkan 1.3 with dynamic rendering, synchronization2, timeline semaphores.
struct Features {
    VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceFeatures2 core{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    Features() {
        core.pNext = &v12;
        v12.pNext = &v13;
    }
    Features(const Features&) = delete;
};

int findQueueFamily(VkPhysicalDevice pd) {
    uint32_t n = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, nullptr);
    std::vector<VkQueueFamilyProperties> families(n);
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, families.data());
    for (uint32_t i = 0; i < n; ++i) {
        const VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
        if ((families[i].queueFlags & need) == need) return int(i);
    }
    return -1;
}

DeviceInfo describe(VkPhysicalDevice pd, uint32_t index) {
    VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &driver};
    vkGetPhysicalDeviceProperties2(pd, &props);
    DeviceInfo d;
    d.index = index;
    d.name = props.properties.deviceName;
    d.type = props.properties.deviceType;
    d.driverName = driver.driverName;
    d.driverInfo = driver.driverInfo;
    d.apiVersion = props.properties.apiVersion;
    d.driverVersion = props.properties.driverVersion;

    Features f;
    vkGetPhysicalDeviceFeatures2(pd, &f.core);
    if (d.apiVersion < VK_API_VERSION_1_3)
        d.whyUnsuitable = "Vulkan " + versionString(d.apiVersion) + " < 1.3";
    else if (!f.v13.dynamicRendering || !f.v13.synchronization2 || !f.v12.timelineSemaphore)
        d.whyUnsuitable = "lacks dynamic rendering, synchronization2 or timeline semaphores";
    else if (findQueueFamily(pd) < 0)
        d.whyUnsuitable = "no graphics+compute queue";
    d.suitable = d.whyUnsuitable.empty();
    return d;
}

int typeRank(VkPhysicalDeviceType t) {
    switch (t) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
        default: return 0;
    }
}

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string available(const std::vector<DeviceInfo>& all) {
    std::string s;
    for (auto& d : all) s += (s.empty() ? "" : ", ") + std::to_string(d.index) + ": " + d.name;
    return s.empty() ? "none" : s;
}

// Picks by request (index or case-insensitive name substring), else the best-ranked suitable device.
Result<uint32_t> choose(const std::vector<DeviceInfo>& all, const std::string& request) {
    if (all.empty()) return fail("no Vulkan device found (install mesa-vulkan-drivers for the lavapipe CPU device)");
    if (!request.empty()) {
        const bool isIndex = std::all_of(request.begin(), request.end(), [](char c) { return std::isdigit(uint8_t(c)); });
        for (auto& d : all) {
            const bool match = isIndex ? std::to_string(d.index) == request
                                       : lower(d.name).find(lower(request)) != std::string::npos;
            if (!match) continue;
            if (!d.suitable) return fail("device '%s' cannot be used: %s", d.name.c_str(), d.whyUnsuitable.c_str());
            return d.index;
        }
        return fail("no Vulkan device matches '%s' (available: %s)", request.c_str(), available(all).c_str());
    }
    int best = -1;
    for (auto& d : all)
        if (d.suitable && (best < 0 || typeRank(d.type) > typeRank(all[size_t(best)].type))) best = int(d.index);
    if (best < 0) return fail("no usable Vulkan 1.3 device (%s: %s)", all[0].name.c_str(), all[0].whyUnsuitable.c_str());
    return uint32_t(best);
}

std::vector<VkPhysicalDevice> physicalDevices(VkInstance instance) {
    uint32_t n = 0;
    vkEnumeratePhysicalDevices(instance, &n, nullptr);
    std::vector<VkPhysicalDevice> pds(n);
    vkEnumeratePhysicalDevices(instance, &n, pds.data());
    return pds;
}

}  // namespace

const char* deviceTypeName(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
        default: return "other";
    }
}

std::string versionString(uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
           std::to_string(VK_API_VERSION_PATCH(v));
}

uint64_t validationMessageCount() { return g_validationMessages.load(); }

ContextOptions optionsFromEnvironment() {
    ContextOptions o;
    if (const char* v = std::getenv("PRISM_VALIDATION"); v && *v && std::strcmp(v, "0") != 0) {
        o.validation = true;
        o.syncValidation = !std::strcmp(v, "sync");
    }
    if (const char* d = std::getenv("PRISM_DEVICE")) o.device = d;
    if (const char* c = std::getenv("PRISM_CACHE_DIR")) o.cacheDir = c;
    return o;
}

// Under AddressSanitizer only: the Vulkan loader dlcloses the driver and the layers with the last instance, and
// LeakSanitizer then finds their process-lifetime allocations (and those of libraries they pulled in, such as
// ICU) unreachable, from an "<unknown module>" that tests/lsan.supp cannot name. Keeping them loaded
// (RTLD_NODELETE) keeps those allocations reachable and the reports attributable. Every binary and test gets
// it, since every Vulkan instance is made here.
namespace {
void keepVulkanLibrariesLoadedForLeakChecks() {
#if defined(__SANITIZE_ADDRESS__)
    static const bool once = [] {
        for (const char* lib : {"libvulkan_lvp.so", "libVkLayer_khronos_validation.so"})
            (void)dlopen(lib, RTLD_NOW | RTLD_NODELETE);
        return true;
    }();
    (void)once;
#endif
}
}  // namespace

Result<std::vector<DeviceInfo>> listDevices() {
    keepVulkanLibrariesLoadedForLeakChecks();
    auto inst = createInstance(false, false, {});
    if (!inst) return std::move(inst).takeError();
    std::vector<DeviceInfo> out;
    auto pds = physicalDevices(inst->instance);
    for (uint32_t i = 0; i < pds.size(); ++i) out.push_back(describe(pds[i], i));
    vkDestroyInstance(inst->instance, nullptr);
    return out;
}

Result<std::unique_ptr<Context>> Context::create(const ContextOptions& options) {
    std::unique_ptr<Context> ctx(new Context());
    PRISM_TRY(ctx->init(options));
    return ctx;
}

Status Context::init(const ContextOptions& options) {
    keepVulkanLibrariesLoadedForLeakChecks();
    validation_ = options.validation;
    auto inst = createInstance(options.validation, options.syncValidation, options.instanceExtensions);
    if (!inst) return std::move(inst).takeError();
    instance_ = inst->instance;
    debugUtils_ = inst->debugUtils;
    if (debugUtils_) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
        VkDebugUtilsMessengerCreateInfoEXT info = messengerInfo();
        if (create) VK_CHECK(create(instance_, &info, nullptr, &messenger_));
    }

    auto pds = physicalDevices(instance_);
    std::vector<DeviceInfo> all;
    for (uint32_t i = 0; i < pds.size(); ++i) all.push_back(describe(pds[i], i));
    auto chosen = choose(all, options.device);
    if (!chosen) return std::move(chosen).takeError();
    physical_ = pds[*chosen];
    info_ = all[*chosen];
    vkGetPhysicalDeviceProperties(physical_, &properties_);
    queueFamily_ = uint32_t(findQueueFamily(physical_));

    // Enable exactly the features Prism relies on (and those the device offers that we use when present).
    Features supported;
    vkGetPhysicalDeviceFeatures2(physical_, &supported.core);
    Features enable;
    enable.v13.dynamicRendering = VK_TRUE;
    enable.v13.synchronization2 = VK_TRUE;
    enable.v13.maintenance4 = VK_TRUE;  // core in 1.3; SPIR-V 1.6 compute shaders use LocalSizeId, which needs it
    enable.v12.timelineSemaphore = VK_TRUE;
    enable.v12.hostQueryReset = supported.v12.hostQueryReset;
    enable.v12.scalarBlockLayout = supported.v12.scalarBlockLayout;
    enable.v12.descriptorIndexing = supported.v12.descriptorIndexing;
    enable.v12.runtimeDescriptorArray = supported.v12.runtimeDescriptorArray;
    enable.v12.shaderSampledImageArrayNonUniformIndexing = supported.v12.shaderSampledImageArrayNonUniformIndexing;
    enable.v12.descriptorBindingPartiallyBound = supported.v12.descriptorBindingPartiallyBound;
    enable.core.features.samplerAnisotropy = supported.core.features.samplerAnisotropy;
    enable.core.features.shaderStorageImageWriteWithoutFormat = supported.core.features.shaderStorageImageWriteWithoutFormat;
    enable.core.features.fillModeNonSolid = supported.core.features.fillModeNonSolid;
    enable.core.features.sampleRateShading = supported.core.features.sampleRateShading;
    enable.core.features.depthClamp = supported.core.features.depthClamp;
    enable.core.features.imageCubeArray = supported.core.features.imageCubeArray;

    std::vector<const char*> deviceExtensions = options.deviceExtensions;
    // Push descriptors keep one-off compute dispatches free of descriptor pools.
    deviceExtensions.push_back(VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);

    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queueInfo{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queueInfo.queueFamilyIndex = queueFamily_;
    queueInfo.queueCount = 1;
    queueInfo.pQueuePriorities = &priority;
    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &enable.core};
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queueInfo;
    info.enabledExtensionCount = uint32_t(deviceExtensions.size());
    info.ppEnabledExtensionNames = deviceExtensions.data();
    VkResult r = vkCreateDevice(physical_, &info, nullptr, &device_);
    if (r != VK_SUCCESS) return fail("vkCreateDevice on '%s' failed: %s", info_.name.c_str(), resultString(r));
    vkGetDeviceQueue(device_, queueFamily_, 0, &queue_);
    cmdPushDescriptorSet = reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(
        vkGetDeviceProcAddr(device_, "vkCmdPushDescriptorSetKHR"));
    if (debugUtils_)  // per context: a pointer from an earlier, destroyed instance may point into an unloaded layer
        setObjectName_ = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
            vkGetInstanceProcAddr(instance_, "vkSetDebugUtilsObjectNameEXT"));

    uint32_t nFamilies = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &nFamilies, nullptr);
    std::vector<VkQueueFamilyProperties> families(nFamilies);
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &nFamilies, families.data());
    if (families[queueFamily_].timestampValidBits > 0) timestampPeriodNs_ = properties_.limits.timestampPeriod;

    VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    poolInfo.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT | VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    poolInfo.queueFamilyIndex = queueFamily_;
    VK_CHECK(vkCreateCommandPool(device_, &poolInfo, nullptr, &oneShotPool_));
    VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VK_CHECK(vkCreateFence(device_, &fenceInfo, nullptr, &oneShotFence_));

    memory_ = std::make_unique<MemoryAllocator>(*this);
    cache_ = std::make_unique<PipelineCache>(*this, options.pipelineCache ? resolveCacheDir(options.cacheDir)
                                                                           : std::filesystem::path());
    PRISM_DEBUG("vulkan: using device %u '%s' (%s, %s)", info_.index, info_.name.c_str(), deviceTypeName(info_.type),
                info_.driverInfo.c_str());
    return {};
}

Context::~Context() {
    if (device_) {
        vkDeviceWaitIdle(device_);
        if (cache_) {
            if (auto s = cache_->save(); !s) PRISM_WARN("%s", s.error().c_str());
            cache_.reset();
        }
        memory_.reset();
        vkDestroyFence(device_, oneShotFence_, nullptr);
        vkDestroyCommandPool(device_, oneShotPool_, nullptr);
        vkDestroyDevice(device_, nullptr);
    }
    if (messenger_) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(instance_, messenger_, nullptr);
    }
    if (instance_) vkDestroyInstance(instance_, nullptr);
}

VkPipelineCache Context::pipelineCache() const { return cache_ ? cache_->handle() : VK_NULL_HANDLE; }

bool Context::pipelineCacheLoaded() const { return cache_ && cache_->loadedFromDisk(); }

std::filesystem::path Context::pipelineCacheFile() const { return cache_ ? cache_->file() : std::filesystem::path(); }

Status Context::savePipelineCache() { return cache_ ? cache_->save() : Status{}; }

void Context::setName(VkObjectType type, uint64_t handle, const char* name) const {
    if (!setObjectName_ || !name || !handle) return;
    VkDebugUtilsObjectNameInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
    info.objectType = type;
    info.objectHandle = handle;
    info.pObjectName = name;
    setObjectName_(device_, &info);
}

void Context::submitAndWait(const std::function<void(VkCommandBuffer)>& record) {
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = oneShotPool_;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VkCommandBuffer cmd;
    VK_CHECK(vkAllocateCommandBuffers(device_, &alloc, &cmd));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
    record(cmd);
    VK_CHECK(vkEndCommandBuffer(cmd));

    VkCommandBufferSubmitInfo cmdInfo{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cmdInfo.commandBuffer = cmd;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &cmdInfo;
    VK_CHECK(vkQueueSubmit2(queue_, 1, &submit, oneShotFence_));
    VkResult r = vkWaitForFences(device_, 1, &oneShotFence_, VK_TRUE, config::kFenceTimeoutNs);
    if (r == VK_TIMEOUT) vkFailed(VK_ERROR_DEVICE_LOST, "vkWaitForFences (GPU work did not finish in time)", __FILE__, __LINE__);
    VK_CHECK(r);
    VK_CHECK(vkResetFences(device_, 1, &oneShotFence_));
    vkFreeCommandBuffers(device_, oneShotPool_, 1, &cmd);
}

}  // namespace prism::vk
