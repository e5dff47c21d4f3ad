// Verbatim from the npm package `glsl-random` 0.0.5 (git://github.com/mattdesl/glsl-random.git),
// file index.glsl.
// Licence: BSD-3-Clause, Copyright (c) 2014, Matt DesLauriers.
highp float random(vec2 co)
{
    highp float a = 12.9898;
    highp float b = 78.233;
    highp float c = 43758.5453;
    highp float dt= dot(co.xy ,vec2(a,b));
    highp float sn= mod(dt,3.14);
    return fract(sin(sn) * c);
}

#pragma glslify: export(random)