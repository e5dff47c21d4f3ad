"""A graph that does what three.js's WaterMesh does, for a like-for-like comparison with it.

``bench/watermesh_compare.py`` renders this graph's TSL module and WaterMesh
(``three/examples/jsm/objects/WaterMesh.js``) in one Chromium page and compares the shaders three.js
builds from them and their frame times. The shading is WaterMesh's, term for term, so the numbers
measure the compiler and not a different effect:

* four taps of one tileable normal map at four scales, scrolling at four speeds, summed and
  remapped (``sum * 0.5 - 1``), then swizzled to a world-space normal (``normalize(noise.xzy)``:
  WaterMesh writes ``noise.xzy.mul( 1.5, 1.0, 1.5 )``, which TSL chains as three scalar factors,
  a uniform scale that the normalisation removes; the graph does what that code does);
* the sun: a Phong highlight (exponent 100, times 2) and a diffuse term (times 0.5);
* the planar reflector's image at the screen position mirrored in x, offset by the normal's xz
  divided by the eye distance (the distortion);
* Schlick's Fresnel with ``F0 = 0.02`` mixing the lit water colour and the reflection.

The world position is ``wg.world_position()``, which three.js feeds from its ``positionWorld``
varying, as WaterMesh reads it. Where the two differ, by design of watergraph's conventions: texture
rows are flipped once (``screen_uv`` and texture coordinates have their origin bottom-left here;
the taps' v axis is negated to read the same texels, and the emitters fold the flip back into those
constants), and divisions by constants are written as multiplications by their reciprocals.
"""

from __future__ import annotations

import watergraph as wg

# WaterMesh's tap layout: (1 / scale of the world xz, scroll velocity per second). WaterMesh
# subtracts the offsets of its second and fourth taps and divides some by negative numbers: the
# velocities here are what those come to (uv1 = uv / 107 - (t / -19, t / 31) scrolls by (1/19, -1/31)).
NORMAL_TAPS = (
    ((1 / 103, 1 / 103), (1 / 17, 1 / 29)),
    ((1 / 107, 1 / 107), (1 / 19, -1 / 31)),
    ((1 / 8907, 1 / 9803), (1 / 101, 1 / 97)),
    ((1 / 1091, 1 / 1027), (-1 / 109, 1 / 113)),
)
F0 = 0.02
# WaterMesh's default water colour 0x7f7f7f, as its shader sees it: three.js's Color turns an sRGB
# hex value into linear (the sRGB transfer function), so 127/255 arrives as about 0.212.
WATER_GREY = ((127 / 255 + 0.055) / 1.055) ** 2.4


@wg.graph
def watermesh_like() -> wg.Value:
    """Planar-mirror water shaded as three.js's WaterMesh shades it."""
    normals = wg.texture("water_normals", "color", doc="tileable normal map (RGB = 0.5 + 0.5 n)", wrap="repeat")
    mirror = wg.texture("reflection", "color", doc="the planar reflector's mirrored-camera render")
    size = wg.uniform("size", wg.float, 1.0, doc="normal-map scale", range=(0.1, 10.0))
    sun_color = wg.uniform("sun_color", wg.vec3, (1.0, 1.0, 1.0), doc="sun colour")
    sun_direction = wg.uniform("sun_direction", wg.vec3, (0.70707, 0.70707, 0.0), doc="unit vector to the sun")
    water_color = wg.uniform("water_color", wg.vec3, (WATER_GREY,) * 3, doc="scattered water colour")
    distortion_scale = wg.uniform("distortion_scale", wg.float, 20.0, doc="reflection distortion",
                                  range=(0.0, 50.0))

    world = wg.world_position()
    xz = world.xz * size
    t = wg.time()
    # v is negated (in the constants, so it costs nothing): watergraph's texture rows run bottom-up and
    # three.js's top-down. On this REPEAT texture the TSL and WGSL emitters flip v to -v inside these
    # same constants (backends/texture_rows.py), so the emitted taps read at WaterMesh's own coordinates.
    taps = [normals.sample(xz * wg.vec2(su, -sv) + wg.vec2(vu, -vv) * t) for (su, sv), (vu, vv) in NORMAL_TAPS]
    noise = ((taps[0] + taps[1] + taps[2] + taps[3]).xyz * 0.5 - 1.0).named("noise")
    normal = wg.normalize(noise.xzy).named("surface_normal")

    to_eye = wg.camera_position() - world
    eye = wg.normalize(to_eye).named("eye_direction")
    highlight = wg.max(wg.dot(eye, wg.normalize(wg.reflect(-sun_direction, normal))), 0.0)
    specular = (wg.pow(highlight, 100.0) * sun_color * 2.0).named("specular")
    diffuse = (wg.max(wg.dot(sun_direction, normal), 0.0) * sun_color * 0.5).named("diffuse")

    distortion = (normal.xz * ((0.001 + 1.0 / wg.length(to_eye)) * distortion_scale)).named("distortion")
    uv = wg.screen_uv()
    mirrored = mirror.sample(wg.vec2(1.0 - uv.x + distortion.x, uv.y - distortion.y)).rgb.named("mirrored")

    theta = wg.max(wg.dot(eye, normal), 0.0).named("cos_theta")
    reflectance = (wg.pow(1.0 - theta, 5.0) * (1.0 - F0) + F0).named("reflectance")
    lit = sun_color * diffuse * 0.3 + theta * water_color
    return wg.mix(lit, mirrored + specular, reflectance)
