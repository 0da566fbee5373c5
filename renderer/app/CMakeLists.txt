# prism_cli: what every Prism command-line binary shares: the --device/--list-devices options (and
# PRISM_DEVICE), a progress bar for TTYs, and the one-line "TOOL: message" error exit.
add_library(prism_cli STATIC devices.cpp progress.cpp errors.cpp measure.cpp)
target_link_libraries(prism_cli PUBLIC prism_vk CLI11::CLI11 PRIVATE nlohmann_json::nlohmann_json prism_warnings)
