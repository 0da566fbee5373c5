# GLSL sources, compiled at build time by prism-shaderc (glslang library) into SPIR-V embedded in prism_shaders.
#
# How to add a shader:
#   1. Put the file under shaders/ (stage from the extension: .comp .vert .frag .geom), e.g. ibl/prefilter.comp.
#      Include shared code with paths relative to this folder: #include "shared/foo.h", "lib/brdf.glsl".
#      Headers used by both C++ and GLSL live in shared/ and start with #include "shared/glsl_cpp.h".
#   2. Add ONE line with its path (relative to shaders/) to PRISM_SHADER_SOURCES below.
#   3. In C++ (link prism_shaders): prism::shader::loadShader("ibl/prefilter.comp") or embedded("...").
# Includes are tracked through a depfile: editing an included header recompiles exactly the shaders using it.
# At run time, PRISM_SHADER_DIR=<repo>/shaders (or loadShader's sourceDir) compiles from source instead, with
# the same include root and options, for hot reload.
set(PRISM_SHADER_SOURCES
  ibl/equirect_to_cube.comp  # IBL bake: equirect -> radiance cube mip 0 (+ specular mip 0)
  ibl/downsample.comp        # IBL bake: radiance pyramid, 2x2 box per level
  ibl/prefilter.comp         # IBL bake: GGX prefiltered specular mips (filtered importance sampling)
  ibl/convolve.comp          # IBL bake: brute-force E/pi and rough GGX mips over a small radiance level
  ibl/sh_project.comp        # IBL bake: SH9 projection, per-group partial sums
  ibl/brdf_lut.comp          # IBL bake: split-sum BRDF LUT
  ibl/sheen_prefilter.comp   # IBL bake (--sheen): Charlie-prefiltered sheen mips, brute force over a radiance level
  ibl/sheen_upsample.comp    # IBL bake (--sheen): sheen mips larger than their compute level, seamless bilinear
  ibl/sheen_lut.comp         # IBL bake (--sheen): sheen LUT (DFG with Ashikhmin V, E with Charlie V)
  render/forward.vert   # forward pass: glTF metallic-roughness + lights + shadows + IBL
  render/forward.frag
  render/forward_debug.frag  # the same with the debug views (own pipelines: no cost to the image)
  render/shadow.vert    # shadow maps (depth only; MASK materials cut holes)
  render/shadow.frag
  render/shadow_opaque.frag
  render/composite.vert   # the composite's full-screen triangle and sky rays
  render/composite.frag   # background behind the resolved image, exposure, tone map -> 8-bit sRGB
  render/composite_hdr.frag  # the same, also writing the scene-linear image (EXR)
  render/composite_msaa.frag      # the two, reading the forward pass's MSAA image (its resolve)
  render/composite_hdr_msaa.frag
  render/composite_sky.frag       # the two, the background alone (outside the visibility path's draws)
  render/composite_hdr_sky.frag
  render/wireframe.frag    # the window's wireframe overlay (polygon mode LINE)
  render/vis.vert          # visibility pass: vertices pulled from the texel buffers, the triangle id as a flat value
  render/vis_mask.vert     #   the same with the uv sets and colour of the MASK alpha test
  render/vis.frag          # visibility pass: the triangle each sample sees (OPAQUE draws)
  render/vis_mask.frag     # the same with the MASK alpha test
  render/shade_1.comp      # visibility path: shade each pixel's surfaces (render/shade.glsl), 1 sample
  render/shade_2.comp      #   2 samples
  render/shade_4.comp      #   4 samples
  render/shade_8.comp      #   8 samples
  render/shade_1_f32.comp  # the same into RGBA32F targets (prism-render --exr-float), 1 sample
  render/shade_2_f32.comp
  render/shade_4_f32.comp
  render/shade_8_f32.comp
  render/classify_1.comp   # visibility path: the pixels with samples of a draw (render/classify.glsl), 1 sample
  render/classify_2.comp
  render/classify_4.comp
  render/classify_8.comp
  test/pattern.comp     # GPU round-trip test: patternValue() into an SSBO and an r32ui image
  test/triangle.vert    # raster smoke test
  test/triangle.frag
)

# prism_add_shaders(TARGET name ROOT dir SOURCES a.comp b.vert ...): a static library embedding the SPIR-V of
# each source (ROOT-relative paths, which are also the names) plus a generated, sorted lookup table, and the
# lookup code of renderer/shader/embedded.cpp. An explicit table, not static constructors, so that a static
# link cannot drop shaders.
function(prism_add_shaders)
  cmake_parse_arguments(S "" "TARGET;ROOT" "SOURCES" ${ARGN})
  set(gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
  set(sources ${S_SOURCES})
  list(SORT sources)  # the table is searched by binary search on the name
  set(outputs "")
  set(decls "")
  set(entries "")
  set(symbols "")
  foreach(src IN LISTS sources)
    if(NOT EXISTS ${S_ROOT}/${src})
      message(FATAL_ERROR "prism_add_shaders: ${S_ROOT}/${src} does not exist")
    endif()
    string(MAKE_C_IDENTIFIER "shader_${src}" symbol)  # same rule as prism::shader::embeddedSymbol()
    if(symbol IN_LIST symbols)
      message(FATAL_ERROR "prism_add_shaders: ${src} is listed twice, or clashes with another name as ${symbol}")
    endif()
    list(APPEND symbols ${symbol})
    set(out ${gen}/${src}.cpp)
    add_custom_command(
      OUTPUT ${out}
      COMMAND prism-shaderc ${S_ROOT}/${src} -o ${out} --name ${src} --symbol ${symbol} -I ${S_ROOT}
              --depfile ${out}.d
      DEPENDS prism-shaderc ${S_ROOT}/${src}
      DEPFILE ${out}.d
      COMMENT "Compiling shader ${src}"
      VERBATIM)
    list(APPEND outputs ${out})
    string(APPEND decls "extern const EmbeddedShader ${symbol};\n")
    string(APPEND entries "        &generated::${symbol},\n")
  endforeach()
  list(LENGTH sources count)
  # Written at configure time (only when its text changes, so no needless rebuilds).
  file(CONFIGURE OUTPUT ${gen}/embedded_registry.cpp @ONLY CONTENT
"// Generated by shaders/CMakeLists.txt (prism_add_shaders). Do not edit: edit the list of shaders there.
#include \"shader/embedded.h\"

namespace prism::shader {
namespace generated {
@decls@}  // namespace generated

namespace detail {
std::span<const EmbeddedShader* const> embeddedTable() {
    static const EmbeddedShader* const table[] = {
@entries@        nullptr,  // keeps the array non-empty when no shader is listed
    };
    return {table, @count@};
}
}  // namespace detail
}  // namespace prism::shader
")
  add_library(${S_TARGET} STATIC ${outputs} ${gen}/embedded_registry.cpp
              ${PROJECT_SOURCE_DIR}/renderer/shader/embedded.cpp)
  target_link_libraries(${S_TARGET} PUBLIC prism_shader PRIVATE prism_warnings)
endfunction()

prism_add_shaders(TARGET prism_shaders ROOT ${CMAKE_CURRENT_SOURCE_DIR} SOURCES ${PRISM_SHADER_SOURCES})
