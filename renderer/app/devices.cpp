#include "app/devices.h"

#include <mutex>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "app/errors.h"
#include "core/log.h"

namespace prism::app {

void addDeviceOptions(CLI::App& app, DeviceOptions& options) {
    app.add_option("--device", options.device,
                   "Vulkan device: INDEX or case-insensitive NAME substring from --list-devices "
                   "(default: $PRISM_DEVICE, else the best suitable device)")
        ->type_name("NAME|INDEX")
        ->check(nonEmpty());
    app.add_flag("--list-devices", options.listDevices, "List the Vulkan devices and exit");
}

vk::ContextOptions contextOptions(const DeviceOptions& options) {
    vk::ContextOptions o = vk::optionsFromEnvironment();
    if (!options.device.empty()) o.device = options.device;
    return o;
}

Result<std::unique_ptr<vk::Context>> createContext(const DeviceOptions& options) {
    return createContext(options, {}, {});
}

Result<std::unique_ptr<vk::Context>> createContext(const DeviceOptions& options,
                                                   const std::vector<const char*>& instanceExtensions,
                                                   const std::vector<const char*>& deviceExtensions) {
    vk::ContextOptions co = contextOptions(options);
    co.instanceExtensions.insert(co.instanceExtensions.end(), instanceExtensions.begin(), instanceExtensions.end());
    co.deviceExtensions.insert(co.deviceExtensions.end(), deviceExtensions.begin(), deviceExtensions.end());
    std::mutex mutex;
    std::vector<std::pair<log::Level, std::string>> held;
    log::Sink previous = log::setSink([&](log::Level level, std::string_view text) {
        std::lock_guard lock(mutex);
        held.emplace_back(level, std::string(text));
    });
    auto ctx = vk::Context::create(co);
    log::setSink(previous);
    if (ctx)
        for (auto& [level, text] : held)
            log::write(level, "%s", text.c_str());
    return ctx;
}

Result<std::string> deviceListText() {
    auto devices = vk::listDevices();
    if (!devices) return std::move(devices).takeError();
    if (devices->empty()) return fail("no Vulkan device found (install mesa-vulkan-drivers for lavapipe)");
    std::string text;
    for (const vk::DeviceInfo& d : *devices) {
        text += std::to_string(d.index) + ": " + d.name + " [" + vk::deviceTypeName(d.type) + "] driver " +
                (d.driverName.empty() ? "?" : d.driverName);
        if (!d.driverInfo.empty()) text += " (" + d.driverInfo + ")";
        text += ", Vulkan " + vk::versionString(d.apiVersion);
        if (!d.suitable) text += "  -- unsuitable: " + d.whyUnsuitable;
        text += '\n';
    }
    return text;
}

Status printDeviceList(std::FILE* out, bool json) {
    if (json) {
        auto devices = vk::listDevices();
        if (!devices) return std::move(devices).takeError();
        if (devices->empty()) return fail("no Vulkan device found (install mesa-vulkan-drivers for lavapipe)");
        nlohmann::ordered_json list = nlohmann::ordered_json::array();
        for (const vk::DeviceInfo& d : *devices)
            list.push_back({{"index", d.index}, {"name", d.name}, {"type", vk::deviceTypeName(d.type)},
                            {"driver", d.driverName}, {"driverInfo", d.driverInfo},
                            {"apiVersion", vk::versionString(d.apiVersion)}, {"suitable", d.suitable},
                            {"whyUnsuitable", d.whyUnsuitable}});
        std::fprintf(out, "%s\n", list.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace).c_str());
        return {};
    }
    auto text = deviceListText();
    if (!text) return std::move(text).takeError();
    std::fputs(text->c_str(), out);
    return {};
}

}  // namespace prism::app
