"""The anchor: nodes/sky.py against three.js r187's own SkyMesh, rendered in headless Chromium.

``tests/skymesh_probe.js`` draws SkyMesh (its TSL vertex and colour nodes, untouched; clouds off)
from a camera at the origin into an RGBA float target on both three.js backends (WebGPU and the
WebGL2 fallback, SwiftShader), for five settings (sun elevation, turbidity, Rayleigh and Mie
factors, Mie g) and two views each: a wide view (100 degree vertical field, tilted 35 degrees up
towards the sun's azimuth: from 15 below the horizon to 85 above) and a 2 degree close-up centred
on the sun. The pixels are the float32 values SkyMesh's colour node returned: no 8-bit read-back,
no tone mapping, no output colour-space conversion (a render target that is not the renderer's
output gets none). Each pixel centre's view direction comes from the camera three.js used (its
``matrixWorld`` and ``projectionMatrixInverse``, read back) in float64, and :func:`sky_radiance`
is evaluated there on the NumPy reference (``watergraph.sample``, float32).

Directions. The comparison is at the view direction SkyMesh's colour node saw, read back per pixel
through a sibling material on SkyMesh's own vertex node (``normalize(positionWorld -
cameraPosition)``, as float32). They differ from the exact pixel-centre rays (computed from the
camera matrices three.js used, in float64) by up to 0.09 degrees in the wide view: SwiftShader
interpolates the far-off, near-clipped box faces with limited sub-pixel precision (0.04 px). That
is the rasteriser, not the sky model, yet at the exact pixel centres it would move the radiance by
up to 6e-2 where the sky changes fastest (the Mie glow, the horizon); the test checks the two sets
of directions agree within :data:`DIRECTION_DEGREES` and compares at SkyMesh's own.

Tolerance, relative, per channel, and why the rest of the difference stays inside it:

* Transcendentals on the device. SwiftShader's ``acos``, ``exp`` and ``pow`` are not float32-exact
  (Vulkan inherits ``acos``'s precision from ``atan``, thousands of ulp), and the model chains them
  (the optical depth's exp, a 1.5 power and a square root over it, HG's 1.5 power near the sun).
  Measured with the node itself rendered on the same SwiftShader device (raw WGSL) against the
  NumPy reference at the same directions: up to 2.2e-3 with the sun 2 degrees or more above the
  horizon, 1.2e-2 with it 1 degree below. Below the horizon the sun's intensity
  ``1000 (1 - exp(-(pi / 1.95 - z) / 1.5))`` is near its cut-off and amplifies an error in
  ``acos`` about 44 times per radian (``d ln E / dz``), and the in-scattering goes as ``E^2``
  there (the 1.5 power times the sunset factor's square root, weight 1 below the horizon).
  Hence :data:`RELATIVE_DAY` 5e-3 and :data:`RELATIVE_DUSK` 2e-2.
* Float32 constants. SkyMesh's literals (17 digits) and the node's (the same formulas, computed in
  float64) round to the same float32 values (``tests/test_sky.py`` checks them to 1e-12); the
  node folds ``0.434 * 0.2 * 1e-17`` into one constant where SkyMesh multiplies at run time,
  ``cos(acos(x))`` into ``x`` and ``pow(mu, 2)`` into ``mu * mu``: an ulp or two before the chains.
* Varyings. SkyMesh computes the sun's intensity and the two extinction coefficients per vertex and
  interpolates them: a constant interpolated can come back an ulp off.
* The sun disc's rim, 50000 per unit of cos theta: rim pixels (the ramp strictly between 0 and 1)
  are held to an absolute bound instead, :data:`RIM_ABSOLUTE` = 760 * 80 * 50000 * 1e-6: the
  device's cos theta (a normalize through ``inversesqrt``, 2 ulp in Vulkan's rules, then a dot
  product) may be 16 ulp (1e-6) off near 1; measured 7 ulp (4.2e-7, 1268 of the disc's 60800).
* Tone mapping. SkyMesh leaves it to the renderer (``renderer.toneMapping``, default none) and the
  output colour space (sRGB) to the canvas; both are off for a float render target, so the
  comparison is of linear radiance, the node's output. 8-bit read-back does not enter.

WebGPU and the WebGL2 fallback give the same figures here (both are SwiftShader). The largest
relative difference per setting is printed (``-s``).
"""

from __future__ import annotations

import base64
import math

import numpy as np
import pytest

import watergraph as wg
from watergraph.harness import browser
from watergraph.nodes.sky import sky_radiance

from . import sky_model
from .conftest import ROOT, need

PROBE = ROOT / "tests" / "skymesh_probe.js"
RELATIVE_DAY = 5e-3
RELATIVE_DUSK = 2e-2
DIRECTION_DEGREES = 0.1
RIM_ABSOLUTE = 760 * 80 * 50000 * 1e-6
WIDE = {"fov": 100.0, "width": 64, "height": 48}
CLOSE = {"fov": 2.0, "width": 24, "height": 24}
SETTINGS = {
    # name: (sun elevation degrees, sun azimuth degrees, turbidity, rayleigh, mieCoefficient, mieDirectionalG)
    "skymesh-defaults": (25.0, 0.0, 2.0, 1.0, 0.005, 0.8),
    "sunset": (2.0, 40.0, 10.0, 3.0, 0.005, 0.7),  # three.js's webgpu_sky example
    "high-sun-clear": (70.0, -60.0, 1.0, 0.5, 0.001, 0.9),
    "hazy": (15.0, 120.0, 20.0, 1.0, 0.05, 0.95),
    "dusk": (-1.0, 200.0, 4.0, 2.0, 0.01, 0.8),
}


def views() -> list[dict]:
    jobs = []
    for elevation, azimuth, turbidity, rayleigh, mie, g in SETTINGS.values():
        sun = sky_model.sun_vector(elevation, azimuth)
        wide_look = sky_model.sun_vector(35.0, azimuth)
        common = {"sun": list(sun), "turbidity": turbidity, "rayleigh": rayleigh, "mieCoefficient": mie,
                  "mieDirectionalG": g}
        jobs.append({**common, **WIDE, "look": list(wide_look)})
        jobs.append({**common, **CLOSE, "look": list(sun)})
    return jobs


def pixel_directions(result: dict, width: int, height: int) -> np.ndarray:
    """World-space view ray through each pixel centre, (H, W, 3), top row first."""
    world = np.array(result["matrixWorld"]).reshape(4, 4).T  # three.js elements are column-major
    unproject = np.array(result["projectionMatrixInverse"]).reshape(4, 4).T
    x = (np.arange(width) + 0.5) / width * 2 - 1
    y = 1 - (np.arange(height) + 0.5) / height * 2  # top row first
    ndc = np.stack(np.broadcast_arrays(x[None, :], y[:, None], 1.0, 1.0), axis=-1)
    view = ndc @ unproject.T
    view = view[..., :3] / view[..., 3:]
    return view @ world[:3, :3].T


def decoded(result: dict, key: str, job: dict) -> np.ndarray:
    image = np.frombuffer(base64.b64decode(result[key]), np.float32).reshape(job["height"], job["width"], 4)
    return image[::-1] if result["rowOrder"] == "bottom-first" else image


def skymesh_renders(backend: str) -> list[tuple[dict, np.ndarray, np.ndarray, np.ndarray]]:
    """Per view: the job, SkyMesh's radiance, the directions its colour node saw, the pixel centres'."""
    session = need(browser.session, "headless Chromium")
    if session.three is None:
        need(lambda: (_ for _ in ()).throw(session.three_missing), "three.js")
    url = session.publish(PROBE.read_text(), ".js")
    jobs = views()
    results = session.page.evaluate("async ([url, job]) => (await import(url)).renderSkyMesh(job)",
                                    [url, {"backend": backend, "views": jobs}])
    return [(job, decoded(result, "pixels", job)[..., :3],
             decoded(result, "directions", job)[..., :3].astype(np.float64) * 2 - 1,
             pixel_directions(result, job["width"], job["height"])) for job, result in zip(jobs, results, strict=True)]


def unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


@pytest.mark.browser
@pytest.mark.parametrize("backend", ["webgpu", "webgl2"])
def test_node_matches_three_skymesh(backend):
    renders = skymesh_renders(backend)
    names = [name for name in SETTINGS for _ in ("wide", "close")]
    worst: dict[str, float] = {}
    for name, (job, skymesh, seen, centres) in zip(names, renders, strict=True):
        angle = np.degrees(np.arccos(np.clip(np.sum(unit(seen) * unit(centres), axis=-1), -1, 1)))
        assert np.max(angle) < DIRECTION_DEGREES, f"{name}: SkyMesh looked {np.max(angle):.3f} degrees off"
        node = wg.sample(sky_radiance, direction=seen.astype(np.float32),
                         sun_direction=np.array(job["sun"], np.float32), turbidity=job["turbidity"],
                         rayleigh=job["rayleigh"], mie_coefficient=job["mieCoefficient"],
                         mie_directional_g=job["mieDirectionalG"], sun_disc=1.0)
        rim = np.clip((unit(seen) @ np.array(job["sun"]) - math.cos(math.radians(32 / 60))) * 50000, 0, 1)
        on_rim = (rim > 0) & (rim < 1)
        relative = float(np.max((np.abs(node - skymesh) / np.abs(skymesh))[~on_rim]))
        rim_error = float(np.max(np.abs(node - skymesh)[on_rim], initial=0.0))
        worst[name] = max(worst.get(name, 0.0), relative)
        bound = RELATIVE_DAY if SETTINGS[name][0] >= 2.0 else RELATIVE_DUSK
        assert relative < bound, f"{name}, {job['fov']} degree view: relative {relative:.2e}"
        assert rim_error < RIM_ABSOLUTE, f"{name}: sun-disc rim off by {rim_error:.1f}"
        if job["fov"] == CLOSE["fov"] and SETTINGS[name][0] > 0:
            assert np.count_nonzero(rim == 1) >= 4, f"{name}: the close-up compares no full sun-disc pixel"
    print(f"\nSkyMesh ({backend}) vs node, largest relative difference off the disc rim:",
          ", ".join(f"{k} {v:.2e}" for k, v in worst.items()))
