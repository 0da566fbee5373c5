// What the visibility path's classify and shade passes share: the per-sample ids of a pixel and the work lists
// (shared/frame.h VisListHeader). The includer defines PRISM_VIS_SAMPLES and declares `dr` (DrawBlock) and `p`.
#extension GL_KHR_shader_subgroup_ballot : require
#ifndef PRISM_VIS_SAMPLES
#error PRISM_VIS_SAMPLES must be defined (render/shade_N.comp, render/classify_N.comp)
#endif
#define S PRISM_VIS_SAMPLES

#if S > 1
layout(set = 0, binding = 13) uniform sampler2DMS visIds;
#else
layout(set = 0, binding = 13) uniform sampler2D visIds;
#endif
// VisListHeader k is words 4k..4k+3 (groupsX, groupsY, groupsZ, count); the uvec2 entries follow the headers.
layout(set = 0, binding = 19, std430) buffer Work { uint words[]; };

uint listCount(uint list) { return words[4u * list + 3u]; }

uint sampleId(ivec2 px, uint s) {
#if S > 1
    return uint(texelFetch(visIds, px, int(s)).r);
#else
    return uint(texelFetch(visIds, px, 0).r);
#endif
}

// Whether a triangle id (1 + its index in the frame; 0 = none) belongs to the dispatch's draw (0 wraps).
bool ofDraw(uint id) { return id - 1u - dr.geometry.z < dr.geometry.w; }

// Entry i of the list starting at entry `base`: uvec2 words after the headers.
uint entryWord(uint base, uint i) { return 4u * p.headerCount + 2u * (base + i); }

// Appends (pixel, mask) for every lane that wants to, one atomic per subgroup.
void append(bool want, uvec2 px, uint mask) {
    const uvec4 ballot = subgroupBallot(want);
    const uint n = subgroupBallotBitCount(ballot);
    uint first = 0u;
    if (subgroupElect() && n > 0u) {
        first = atomicAdd(words[4u * p.outList + 3u], n);
        atomicMax(words[4u * p.outList], (first + n + 63u) / 64u);
    }
    first = subgroupBroadcastFirst(first);
    const uint i = first + subgroupBallotExclusiveBitCount(ballot);
    if (want && i < p.capacity) {
        const uint w = entryWord(p.outBase, i);
        words[w] = px.x | (px.y << 16);
        words[w + 1u] = mask;
    }
}
