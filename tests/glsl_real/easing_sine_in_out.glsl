// Verbatim from the npm package `glsl-easings` 1.0.0 (git://github.com/hughsk/glsl-easings.git),
// file sine-in-out.glsl.
// Licence: MIT.
#ifndef PI
#define PI 3.141592653589793
#endif

float sineInOut(float t) {
  return -0.5 * (cos(PI * t) - 1.0);
}

#pragma glslify: export(sineInOut)
