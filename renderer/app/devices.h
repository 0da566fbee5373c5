// Device choice for every Prism binary: `--device NAME|INDEX` (a case-insensitive name substring or the index
// that --list-devices prints; default $PRISM_DEVICE, else the automatic choice of vk::Context) and
// `--list-devices` (one line per Vulkan physical device, with the reason an unsuitable one cannot be used).
#pragma once
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/result.h"
#include "vk/context.h"

namespace prism::app {

struct DeviceOptions {
    std::string device;  // empty: $PRISM_DEVICE or automatic
    bool listDevices = false;
};

// Adds --device and --list-devices to `app`, storing into `options` (which must outlive the parse).
void addDeviceOptions(CLI::App& app, DeviceOptions& options);

// vk::optionsFromEnvironment() (PRISM_VALIDATION, PRISM_DEVICE, PRISM_CACHE_DIR) with --device on top.
vk::ContextOptions contextOptions(const DeviceOptions& options);

// vk::Context::create with contextOptions(options). Messages logged while the instance is made (the loader's,
// reported through the debug messenger when PRISM_VALIDATION is on) are held back and replayed only if the
// context comes up: on failure the returned one-line error says everything ("no Vulkan driver found ...").
Result<std::unique_ptr<vk::Context>> createContext(const DeviceOptions& options);
// The same with extra instance and device extensions (a window's surface and swapchain).
Result<std::unique_ptr<vk::Context>> createContext(const DeviceOptions& options,
                                                   const std::vector<const char*>& instanceExtensions,
                                                   const std::vector<const char*>& deviceExtensions);

// Lines like "0: llvmpipe (LLVM 15.0.6, 256 bits) [cpu] driver llvmpipe (Mesa 22.3.6 ...), Vulkan 1.3.230",
// with "  -- unsuitable: REASON" appended where it applies. Fails when no Vulkan driver is present.
Result<std::string> deviceListText();
// Prints deviceListText() to `out`, or with `json` one JSON array of {"index", "name", "type", "driver",
// "driverInfo", "apiVersion", "suitable", "whyUnsuitable"} (--list-devices --json).
Status printDeviceList(std::FILE* out, bool json = false);

}  // namespace prism::app
