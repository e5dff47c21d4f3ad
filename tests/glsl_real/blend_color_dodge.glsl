// Verbatim from the npm package `glsl-blend` 1.0.3 (git@github.com:jamieowen/glsl-blend.git),
// file color-dodge.glsl.
// Licence: MIT, Copyright (c) 2015 Jamie Owen.
float blendColorDodge(float base, float blend) {
	return (blend==1.0)?blend:min(base/(1.0-blend),1.0);
}

vec3 blendColorDodge(vec3 base, vec3 blend) {
	return vec3(blendColorDodge(base.r,blend.r),blendColorDodge(base.g,blend.g),blendColorDodge(base.b,blend.b));
}

vec3 blendColorDodge(vec3 base, vec3 blend, float opacity) {
	return (blendColorDodge(base, blend) * opacity + base * (1.0 - opacity));
}

#pragma glslify: export(blendColorDodge)