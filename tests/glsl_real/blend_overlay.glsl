// Verbatim from the npm package `glsl-blend` 1.0.3 (git@github.com:jamieowen/glsl-blend.git),
// file overlay.glsl.
// Licence: MIT, Copyright (c) 2015 Jamie Owen.
float blendOverlay(float base, float blend) {
	return base<0.5?(2.0*base*blend):(1.0-2.0*(1.0-base)*(1.0-blend));
}

vec3 blendOverlay(vec3 base, vec3 blend) {
	return vec3(blendOverlay(base.r,blend.r),blendOverlay(base.g,blend.g),blendOverlay(base.b,blend.b));
}

vec3 blendOverlay(vec3 base, vec3 blend, float opacity) {
	return (blendOverlay(base, blend) * opacity + base * (1.0 - opacity));
}

#pragma glslify: export(blendOverlay)