// KHR_materials_sheen's BRDF terms: the "Charlie" distribution and the Estevez-Kulla visibility (Estevez &
// Kulla 2017, "Production Friendly Microfacet Sheen BRDF"), and the cheaper Ashikhmin/Neubelt visibility
// (Ashikhmin & Premoze 2007; Neubelt & Pettineo 2013). alpha = sheen roughness^2, clamped below at 0.07 as the
// Enterprise PBR model does: under it the lambda fit is out of its range and E exceeds 1.
#ifndef PRISM_LIB_SHEEN_GLSL
#define PRISM_LIB_SHEEN_GLSL

// D(h) = (2 + 1/alpha) sin(theta_h)^(1/alpha) / (2 pi).
float charlieD(float nh, float alpha) {
    const float sin2 = max(0.0, 1.0 - nh * nh);
    return (2.0 + 1.0 / alpha) * pow(sin2, 0.5 / alpha) * (0.5 / 3.14159265358979323846);
}

// V = 1 / (4 (n.l + n.v - n.l n.v)); contains the 1/(4 n.l n.v) of the microfacet BRDF, f = D V.
float sheenVisibilityAshikhmin(float nl, float nv) { return 1.0 / (4.0 * (nl + nv - nl * nv)); }

// The Estevez-Kulla fit of Lambda: parameters interpolated in (1 - alpha)^2 between the alpha = 1 and 0 rows.
float sheenLambdaFit(float x, float alpha) {
    const float t = (1.0 - alpha) * (1.0 - alpha);
    const float a = mix(21.5473, 25.3245, t), b = mix(3.82987, 3.32435, t), c = mix(0.19823, 0.16801, t);
    const float d = mix(-1.97760, -1.27393, t), e = mix(-4.32054, -4.85967, t);
    return a / (1.0 + b * pow(x, c)) + d * x + e;
}
float sheenLambda(float cosTheta, float alpha) {
    return cosTheta < 0.5 ? exp(sheenLambdaFit(cosTheta, alpha))
                          : exp(2.0 * sheenLambdaFit(0.5, alpha) - sheenLambdaFit(1.0 - cosTheta, alpha));
}

// V = G2 / (4 n.l n.v) with G2 = 1 / (1 + Lambda(v) + Lambda(l)) (not clamped: the model's value).
float sheenVisibilityCharlie(float nl, float nv, float alpha) {
    return 1.0 / ((1.0 + sheenLambda(nv, alpha) + sheenLambda(nl, alpha)) * (4.0 * nv * nl));
}

#endif
