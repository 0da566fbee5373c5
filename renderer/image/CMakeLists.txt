# prism_image: float images and their files (HDR, PNG, JPEG, EXR, KTX2), the GPU pixel packers and image comparison.
# Vulkan headers only, for the VkFormat enum: this library never talks to a device.
add_library(prism_image STATIC image.cpp pack.cpp hdr.cpp png.cpp exr.cpp ktx2.cpp compare.cpp)
target_link_libraries(prism_image PUBLIC prism_core Vulkan::Headers
                      PRIVATE OpenEXR::OpenEXR prism::stb ZLIB::ZLIB prism_warnings)
