// Debug views by name (prism-render --debug, the window's panel, input scripts): the kDebug* values of
// shaders/shared/frame.h. Material views show the value as a colour; "depth" and "world-normal" are raw
// (for EXR layers); "ibl-only" / "direct-only" are the full shading with one kind of light.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

namespace prism::passes {

const char* debugViewName(uint32_t view);  // "none", "base-color", ...; "?" out of range
bool parseDebugView(std::string_view name, uint32_t& view);
std::string debugViewList();  // "none, base-color, ..., shadow" for messages
uint32_t debugViewCount();

}  // namespace prism::passes
