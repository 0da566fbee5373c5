// Cube-map and equirect direction conventions (see shared/ibl.h). Face order +X -X +Y -Y +Z -Z; inside a
// face, (a, b) = 2 * (s, t) - 1 with s to the right and t down, inverted from the Vulkan spec's face table
// (sc, tc, ma): +X (-z, -y, x), -X (z, -y, -x), +Y (x, z, y), -Y (x, -z, -y), +Z (x, -y, z), -Z (-x, -y, -z).
#ifndef PRISM_LIB_CUBE_GLSL
#define PRISM_LIB_CUBE_GLSL

const float PI = 3.14159265358979323846;

// Unnormalised direction through face coordinates (a, b) in [-1, 1].
vec3 cubeDirection(uint face, float a, float b) {
    switch (face) {
        case 0u: return vec3(1.0, -b, -a);
        case 1u: return vec3(-1.0, -b, a);
        case 2u: return vec3(a, 1.0, b);
        case 3u: return vec3(a, -1.0, -b);
        case 4u: return vec3(a, -b, 1.0);
        default: return vec3(-a, -b, -1.0);
    }
}

// Unit direction through the centre of texel (x, y) of a face of size n.
vec3 cubeTexelDirection(uint face, uvec2 xy, uint n) {
    const vec2 ab = (vec2(xy) + 0.5) * (2.0 / float(n)) - 1.0;
    return normalize(cubeDirection(face, ab.x, ab.y));
}

// Exact solid angle of the texel (x, y) of a face of size n: the area element of the unit cube projected onto
// the sphere, integrated between the texel's corners (atan2 corner formula).
float cubeAreaElement(float a, float b) { return atan(a * b, sqrt(a * a + b * b + 1.0)); }
float cubeTexelSolidAngle(uvec2 xy, uint n) {
    const float inv = 2.0 / float(n);
    const vec2 lo = vec2(xy) * inv - 1.0, hi = lo + inv;
    return cubeAreaElement(lo.x, lo.y) - cubeAreaElement(lo.x, hi.y) - cubeAreaElement(hi.x, lo.y) +
           cubeAreaElement(hi.x, hi.y);
}

// A direction turned into the environment's frame: rotated about +Y by the angle whose cosine and sine are c and s
// (the scene's environment rotation; the bake's --rotate).
vec3 rotateY(vec3 d, float c, float s) { return vec3(c * d.x + s * d.z, d.y, -s * d.x + c * d.z); }

// Equirect texture coordinate of a unit direction: u = 0.5 + atan2(z, x) / 2pi, v = acos(y) / pi.
vec2 equirectUv(vec3 d) {
    return vec2(0.5 + atan(d.z, d.x) * (0.5 / PI), acos(clamp(d.y, -1.0, 1.0)) * (1.0 / PI));
}

#endif
