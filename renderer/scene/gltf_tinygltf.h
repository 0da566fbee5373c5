// The one place tiny_gltf.h is included from. The build defines TINYGLTF_NO_STB_IMAGE and
// TINYGLTF_NO_STB_IMAGE_WRITE for every user (third_party/CMakeLists.txt, prism::tinygltf), so tinygltf never
// decodes an image: scene/gltf.cpp installs a loader that keeps the encoded bytes for prism_image. JSON is the
// system nlohmann (tinygltf's default). The header is a system header; the pragmas keep -Werror safe even if it
// is found elsewhere.
#pragma once

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wall"
#pragma GCC diagnostic ignored "-Wextra"
#pragma GCC diagnostic ignored "-Wshadow"
#include <tiny_gltf.h>
#pragma GCC diagnostic pop
