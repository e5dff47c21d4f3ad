// Verbatim from the npm package `glsl-easings` 1.0.0 (git://github.com/hughsk/glsl-easings.git),
// file quintic-in-out.glsl.
// Licence: MIT.
float qinticInOut(float t) {
  return t < 0.5
    ? +16.0 * pow(t, 5.0)
    : -0.5 * pow(2.0 * t - 2.0, 5.0) + 1.0;
}

#pragma glslify: export(qinticInOut)
