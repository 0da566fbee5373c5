// The visibility path's shade pass (compute): every pixel of a rectangle, once per surface its samples see.
//
// The visibility pass stored, per sample, which triangle covers it (render/vis.frag). Here each invocation reads
// its pixel's samples, rebuilds the triangle of the first one not yet shaded (its three vertices from the scene
// buffers), evaluates its edge functions at the pixel centre for perspective-correct barycentrics, and
// shades that point with lib/surface.glsl, the forward pass's code. The shade counts for every sample of that
// triangle and of one neighbour in the mesh (a triangle sharing a vertex with it) that lies on its plane: there
// the mesh is one smooth surface, whose attributes continue across the shared edge, and is shaded once, while
// a silhouette, a crease, an occluding part of the same mesh, a seam (where the mesh's vertices are split, as
// for a uv seam or a hard edge, the attributes jump) or another draw gets its own shade. The weighted sum is
// the resolved, premultiplied radiance that MSAA would give (alpha = coverage).
//
// Why: lavapipe shades a fragment shader in 4x4 blocks, for every triangle touching a block, so a mesh of
// pixel-sized triangles (DamagedHelmet: 46k triangles on ~95k pixels at 1280x720) paid for its shading many
// times over. Here a pixel is shaded about once; the rasterizer's work per triangle is a trivial shader.
//
// Per draw, with the draw and its material as uniforms (on lavapipe a load that differs per lane is a gather,
// a uniform one a scalar load), the shade pass runs twice, as indirect dispatches over work lists
// (render/vis_lists.glsl): over list A, the pixels with samples of the draw (render/classify.glsl), shading
// their first surface and appending the pixels with samples left to list B; then over list B, shading the
// rest. No branch skips work on lavapipe 22.3, and a loop runs as often as its busiest lane, so the lists keep
// every lane on a pixel that needs the work. Samples of other draws are left to their dispatches; each adds
// what it shaded to the output image.
#extension GL_EXT_control_flow_attributes : require
#define PRISM_EXPLICIT_GRADIENTS
#include "shared/frame.h"
#include "shared/material.h"

layout(local_size_x = 64) in;

// The radiance target (Renderer's HdrTargets): imageLoad needs its format in the shader on lavapipe, which has no
// shaderStorageImageReadWithoutFormat, so RGBA32F has its own shade_N_f32.comp.
#ifdef PRISM_SHADE_RGBA32F
layout(set = 0, binding = 15, rgba32f) uniform image2D outImage;
#else
layout(set = 0, binding = 15, rgba16f) uniform image2D outImage;
#endif
layout(set = 0, binding = 16, std140) uniform DrawBlock { VisDraw dr; };
#include "render/scene_texels.glsl"
layout(push_constant, std430) uniform Push { VisPush p; };

#include "render/vis_lists.glsl"
#include "lib/surface.glsl"

#if S > 1
layout(set = 0, binding = 14) uniform sampler2DMS visDepth;
#else
layout(set = 0, binding = 14) uniform sampler2D visDepth;
#endif

// Vulkan's standard sample locations (the renderer takes this path only where the device uses them).
#if S == 1
const vec2 kSampleLocations[1] = vec2[](vec2(0.5));
#elif S == 2
const vec2 kSampleLocations[2] = vec2[](vec2(0.75), vec2(0.25));
#elif S == 4
const vec2 kSampleLocations[4] = vec2[](vec2(0.375, 0.125), vec2(0.875, 0.375), vec2(0.125, 0.625), vec2(0.625, 0.875));
#else
const vec2 kSampleLocations[8] =
    vec2[](vec2(0.5625, 0.3125), vec2(0.4375, 0.6875), vec2(0.8125, 0.5625), vec2(0.3125, 0.1875),
           vec2(0.1875, 0.8125), vec2(0.0625, 0.4375), vec2(0.6875, 0.9375), vec2(0.9375, 0.0625));
#endif
// A sample of a neighbouring triangle joins this shade when its depth is off this triangle's plane by at most
// kPlaneTolerance of the plane's depth change over a pixel (|d/dx| + |d/dy|) plus kBendTolerance of the depth
// change over a pixel of a plane tilted 45 degrees to the view ray (faceOnDepthStep). The second term is what
// lets a surface facing the camera, whose depth hardly changes across the pixel, join its neighbours: tan(6
// degrees), a neighbour bent away by 6 degrees one pixel from the edge.
const float kPlaneTolerance = 0.05;
const float kBendTolerance = 0.105;

// How far the NDC depth moves over one pixel at depth d across a plane tilted 45 degrees to the view ray: the
// depth's derivative along the ray times a pixel's world size there. Perspective (clip w = -z_view, reversed or
// not): d = -P22 - P32 / z, so d'(z) = P32 / z^2, and a pixel is |z| 2 / (|P11| height) wide, which makes
// |d + P22| 2 / (|P11| height); orthographic: d'(z) = P22 and the pixel 2 / (|P11| height).
float faceOnDepthStep(float d) {
    const float p22 = frame.proj[2][2];
    const float slope = frame.cameraPos.w > 0.5 ? abs(d + p22) : abs(p22);
    return slope * 2.0 * frame.viewport.w / abs(frame.proj[1][1]);
}

// Vertex index j of triangle `tri` of the dispatch's draw (its vertexOffset added).
uint triangleVertex(uint tri, uint j) { return vertexAt(dr.geometry.x + 3u * tri + j, int(dr.geometry.y)); }

// Whether triangle `tri` has one of the vertices v: a neighbour across an edge or a corner of the mesh.
bool sharesVertex(uint tri, uint v[3]) {
    bool shares = false;
    [[unroll]] for (uint j = 0u; j < 3u; ++j) {
        const uint i = triangleVertex(tri, j);
        shares = shares || i == v[0] || i == v[1] || i == v[2];
    }
    return shares;
}


// Perspective-correct barycentrics at an NDC point from the triangle's edge functions: with c_i the clip-space
// (x, y, w) of its vertices, the rows of the inverse of [c0 c1 c2] are cross(c1, c2), cross(c2, c0) and
// cross(c0, c1) (the columns of `edges`), and their dot products with (x, y, 1) are the barycentrics up to a
// common factor (2D homogeneous rasterization, Olano & Greer 1997). Exact for perspective and orthographic
// projections alike, and for triangles that cross w = 0; outside the triangle too.
vec3 barycentrics(vec3 u) {
    const float sum = u.x + u.y + u.z;
    return sum != 0.0 ? u / sum : vec3(1.0 / 3.0);  // 0: the triangle is seen edge-on
}

void main() {
    const uint count = listCount(p.inList);
    const bool valid = gl_GlobalInvocationID.x < count;
    const uint word = entryWord(p.inBase, min(gl_GlobalInvocationID.x, max(count, 1u) - 1u));
    const uint packed = words[word], mask = valid ? words[word + 1u] : 0u;
    const ivec2 px = ivec2(packed & 0xffffu, packed >> 16);
    const vec2 centre = vec2(px) + 0.5;

    uint ids[S];
    float depth[S];
    bool pending[S];
    [[unroll]] for (uint s = 0u; s < S; ++s) {
        ids[s] = sampleId(px, s);
#if S > 1
        depth[s] = texelFetch(visDepth, px, int(s)).r;
#else
        depth[s] = texelFetch(visDepth, px, 0).r;
#endif
        pending[s] = (mask & (1u << s)) != 0u;
    }

    vec4 sum = vec4(0.0);
    for (uint k = 0u; k < p.maxClusters; ++k) {
        // The first sample not shaded yet: its triangle is this iteration's surface.
        bool found = false;
        uint id = 0u;
        [[unroll]] for (uint s = 0u; s < S; ++s) {
            if (pending[s] && !found) {
                found = true;
                id = ids[s];
            }
        }
        if (!found) break;
        const uint tri = id - 1u - dr.geometry.z;
        uint v[3];
        [[unroll]] for (uint j = 0u; j < 3u; ++j) v[j] = triangleVertex(tri, j);
        vec3 w[3];
        vec4 c[3];   // clip space
        vec2 pz[3];  // (position.z, normal.x)
        [[unroll]] for (uint j = 0u; j < 3u; ++j) {
            pz[j] = vertexPair(v[j], 1u);
            w[j] = (dr.world * vec4(vertexPair(v[j], 0u), pz[j].x, 1.0)).xyz;
            c[j] = frame.viewProj * vec4(w[j], 1.0);
        }
        const mat3 edges = mat3(cross(c[1].xyw, c[2].xyw), cross(c[2].xyw, c[0].xyw), cross(c[0].xyw, c[1].xyw));
        // The pixel centre and its neighbours to the right and below, in NDC (a pixel is 2 / size).
        const vec2 step = 2.0 * frame.viewport.zw;
        const vec3 u = vec3(centre * step - 1.0, 1.0) * edges;
        const vec3 bc = barycentrics(u);
        const vec3 bcx = barycentrics(u + step.x * vec3(edges[0].x, edges[1].x, edges[2].x));
        const vec3 bcy = barycentrics(u + step.y * vec3(edges[0].y, edges[1].y, edges[2].y));

        SurfaceInput si;
        si.worldPos = bc.x * w[0] + bc.y * w[1] + bc.z * w[2];
        si.dpdx = (bcx.x - bc.x) * w[0] + (bcx.y - bc.y) * w[1] + (bcx.z - bc.z) * w[2];
        si.dpdy = (bcy.x - bc.x) * w[0] + (bcy.y - bc.y) * w[1] + (bcy.z - bc.z) * w[2];
        const mat3 normalMatrix = mat3(dr.normal0.xyz, dr.normal1.xyz, dr.normal2.xyz);
        const float mirror = (dr.flags.x & kDrawMirrored) != 0u ? -1.0 : 1.0;
        vec3 n = vec3(0.0);
        vec4 t = vec4(0.0), uv = vec4(0.0), uvx = vec4(0.0), uvy = vec4(0.0), color = vec4(0.0);
        // Only the attributes the pipeline's draws use (kSurfaceFeatures): one or two texel fetches per vertex each.
        [[unroll]] for (uint j = 0u; j < 3u; ++j) {
            n += bc[j] * vec3(pz[j].y, vertexPair(v[j], 2u));
            if (feature(kFeatureTangentFrame)) t += bc[j] * vec4(vertexPair(v[j], 3u), vertexPair(v[j], 4u));
            vec4 tex = vec4(vertexPair(v[j], 5u), 0.0, 0.0);
            if (feature(kFeatureUv1)) tex.zw = vertexPair(v[j], 6u);
            uv += bc[j] * tex;
            uvx += bcx[j] * tex;
            uvy += bcy[j] * tex;
            if (feature(kFeatureVertexColor)) color += bc[j] * vec4(vertexPair(v[j], 7u), vertexPair(v[j], 8u));
        }
        si.normal = normalMatrix * n;
        si.tangent = vec4(mat3(dr.world) * t.xyz, t.w * mirror);
        si.uv = uv;
        si.duvdx = uvx - uv;
        si.duvdy = uvy - uv;
        si.color = color;
        si.hasTangents = (dr.flags.x & kDrawHasTangents) != 0u;
        // The rasterizer's facing: the sign of the triangle's area in framebuffer coordinates, from the
        // homogeneous determinant of its clip-space (x, y, w), det [c0 c1 c2] = c0 . cross(c1, c2), valid for
        // triangles crossing w = 0 too (Olano & Greer 1997). Counter-clockwise (negative determinant with Vulkan's
        // y-down) is front, clockwise for a mirrored draw, as the pipeline's front face says.
        const bool ccw = dot(c[0].xyw, edges[0]) < 0.0;
        si.frontFacing = mirror > 0.0 ? ccw : !ccw;

        // The samples this shade stands for: the same triangle's, and those of the first other triangle among the
        // pending samples when it is a neighbour in the mesh (one, so that its three index fetches are the only
        // extra cost; a third triangle in the pixel gets a shade of its own) lying on (nearly) this plane. Depth
        // is affine across a plane in screen space, so the plane's depth at each sample's standard location is
        // exact; a neighbour of a smooth mesh bends away from it by a small fraction of a pixel's depth change, a
        // crease or a fold by more. Without the neighbour test a sample across a uv seam took this triangle's
        // texels: DamagedHelmet's render was 51 dB from the forward pass's MSAA, 65 dB with it.
        const vec3 cz = vec3(c[0].z, c[1].z, c[2].z), cw = vec3(c[0].w, c[1].w, c[2].w);
        const float d0 = dot(bc, cz) / dot(bc, cw);
        const float ddx = dot(bcx, cz) / dot(bcx, cw) - d0, ddy = dot(bcy, cz) / dot(bcy, cw) - d0;
        const float tolerance =
            kPlaneTolerance * (abs(ddx) + abs(ddy)) + kBendTolerance * faceOnDepthStep(d0) + 1e-6 * abs(d0);
        uint other = id;
        [[unroll]] for (uint s = 0u; s < S; ++s)
            if (pending[s] && ids[s] != id && other == id) other = ids[s];
        const bool neighbour = other != id && sharesVertex(other - 1u - dr.geometry.z, v);
        uint covered = 0u;
        [[unroll]] for (uint s = 0u; s < S; ++s) {
            const vec2 o = kSampleLocations[s] - 0.5;
            const bool onPlane = abs(depth[s] - (d0 + o.x * ddx + o.y * ddy)) <= tolerance;
            if (pending[s] && (ids[s] == id || (ids[s] == other && neighbour && onPlane))) {
                pending[s] = false;
                ++covered;
            }
        }
        bool discarded;  // MASK: the visibility pass's alpha test decided coverage
        const vec4 radiance = shadeSurface(material, si, discarded);
        sum += radiance * (float(covered) / float(S));
    }
    uint left = 0u;
    [[unroll]] for (uint s = 0u; s < S; ++s)
        if (pending[s]) left |= 1u << s;
    append(left != 0u, uvec2(px), left);
    if (valid) imageStore(outImage, px, imageLoad(outImage, px) + sum);
}
