// GLSL mod (floored): TSL's mod follows the backend's %, which truncates on WebGPU. A JS helper
// takes x once, so its node is shared (three.js gives a node used twice one temporary).
