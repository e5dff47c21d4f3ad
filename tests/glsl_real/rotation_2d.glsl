// Verbatim from the npm package `glsl-rotate` 2.0.1 (git+https://github.com/dmnsgn/glsl-rotate.git),
// file rotation-2d.glsl.
// Licence: MIT, Copyright (C) 2018 Damien Seguin.
mat2 rotation2d(float angle) {
  float s = sin(angle);
  float c = cos(angle);

  return mat2(
    c, -s,
    s, c
  );
}

#pragma glslify: export(rotation2d)
