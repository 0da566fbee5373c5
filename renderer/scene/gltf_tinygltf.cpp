// tinygltf's implementation, compiled once (TINYGLTF_IMPLEMENTATION in exactly one translation unit).
#define TINYGLTF_IMPLEMENTATION
#include "scene/gltf_tinygltf.h"
