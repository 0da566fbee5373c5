// The glTF 2.0 reference BRDF terms (Appendix B): GGX distribution, height-correlated Smith visibility,
// Schlick Fresnel. alpha = perceptual roughness squared.
#ifndef PRISM_LIB_BRDF_GLSL
#define PRISM_LIB_BRDF_GLSL

float distributionGgx(float nh, float alpha) {
    const float a2 = alpha * alpha;
    const float d = nh * nh * (a2 - 1.0) + 1.0;
    return a2 / (3.14159265358979323846 * d * d);
}

// V = G / (4 n.l n.v), height-correlated Smith (Heitz 2014), as the glTF spec writes it.
float visibilitySmithGgxCorrelated(float nl, float nv, float alpha) {
    const float a2 = alpha * alpha;
    const float ggxV = nl * sqrt(nv * nv * (1.0 - a2) + a2);
    const float ggxL = nv * sqrt(nl * nl * (1.0 - a2) + a2);
    const float s = ggxV + ggxL;
    return s > 0.0 ? 0.5 / s : 0.0;
}

float schlickWeight(float vh) {
    const float m = clamp(1.0 - vh, 0.0, 1.0);
    const float m2 = m * m;
    return m2 * m2 * m;
}

// Smith G1 for GGX (the masking of one direction).
float smithG1Ggx(float nx, float alpha) {
    const float a2 = alpha * alpha;
    return 2.0 * nx / (nx + sqrt(a2 + (1.0 - a2) * nx * nx));
}

#endif
