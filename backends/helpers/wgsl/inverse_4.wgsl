    let a = m[0]; let b = m[1]; let c = m[2]; let e = m[3];
    let s0 = a.x * b.y - b.x * a.y; let s1 = a.x * b.z - b.x * a.z; let s2 = a.x * b.w - b.x * a.w;
    let s3 = a.y * b.z - b.y * a.z; let s4 = a.y * b.w - b.y * a.w; let s5 = a.z * b.w - b.z * a.w;
    let c5 = c.z * e.w - e.z * c.w; let c4 = c.y * e.w - e.y * c.w; let c3 = c.y * e.z - e.y * c.z;
    let c2 = c.x * e.w - e.x * c.w; let c1 = c.x * e.z - e.x * c.z; let c0 = c.x * e.y - e.x * c.y;
    let d = 1.0 / (s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0);
    return mat4x4f(
        vec4f(b.y * c5 - b.z * c4 + b.w * c3, -a.y * c5 + a.z * c4 - a.w * c3,
              e.y * s5 - e.z * s4 + e.w * s3, -c.y * s5 + c.z * s4 - c.w * s3) * d,
        vec4f(-b.x * c5 + b.z * c2 - b.w * c1, a.x * c5 - a.z * c2 + a.w * c1,
              -e.x * s5 + e.z * s2 - e.w * s1, c.x * s5 - c.z * s2 + c.w * s1) * d,
        vec4f(b.x * c4 - b.y * c2 + b.w * c0, -a.x * c4 + a.y * c2 - a.w * c0,
              e.x * s4 - e.y * s2 + e.w * s0, -c.x * s4 + c.y * s2 - c.w * s0) * d,
        vec4f(-b.x * c3 + b.y * c1 - b.z * c0, a.x * c3 - a.y * c1 + a.z * c0,
              -e.x * s3 + e.y * s1 - e.z * s0, c.x * s3 - c.y * s1 + c.z * s0) * d);
