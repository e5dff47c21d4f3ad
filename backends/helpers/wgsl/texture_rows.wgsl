// Texture rows: watergraph's v runs bottom-up, WebGPU's top-down. The flip is folded into each
// read's coordinate where exact: -v on a REPEAT texture (the texel 1 - v reads), 1 - v on a clamped one.
