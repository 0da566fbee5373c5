# tests of gpu: GpuScene (buffers, materials, textures and their GPU mips, samplers) and GpuEnvironment (uniform,
# HDR bake + cache, prism-bake directories).
prism_add_test(prism_gpu_tests GPU SOURCES gpu_scene_test.cpp environment_test.cpp texture_packing_test.cpp LIBS prism_gpu)
