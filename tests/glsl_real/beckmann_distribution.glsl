// Verbatim from the npm package `glsl-specular-beckmann` 1.1.2 (git://github.com/stackgl/glsl-specular-beckmann.git),
// file distribution.glsl.
// Licence: MIT, Copyright (c) 2014 Mikola Lysenko.
float beckmannDistribution(float x, float roughness) {
  float NdotH = max(x, 0.0001);
  float cos2Alpha = NdotH * NdotH;
  float tan2Alpha = (cos2Alpha - 1.0) / cos2Alpha;
  float roughness2 = roughness * roughness;
  float denom = 3.141592653589793 * roughness2 * cos2Alpha * cos2Alpha;
  return exp(tan2Alpha / roughness2) / denom;
}

#pragma glslify: export(beckmannDistribution)