// Verbatim from the npm package `glsl-easings` 1.0.0 (git://github.com/hughsk/glsl-easings.git),
// file circular-in-out.glsl.
// Licence: MIT.
float circularInOut(float t) {
  return t < 0.5
    ? 0.5 * (1.0 - sqrt(1.0 - 4.0 * t * t))
    : 0.5 * (sqrt((3.0 - 2.0 * t) * (2.0 * t - 1.0)) + 1.0);
}

#pragma glslify: export(circularInOut)
