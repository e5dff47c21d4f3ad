"""The browser demo in real Chromium: both waters on both three.js backends, by their own measures."""

from __future__ import annotations

import io

import numpy as np
import pytest
from PIL import Image

from watergraph import webdemo
from watergraph.harness import browser

from .conftest import ROOT, need

pytestmark = pytest.mark.browser  # every test here loads the demo page in Chromium


@pytest.fixture(scope="module")
def site():
    built = webdemo.build_site(ROOT / "examples")
    server = need(lambda: webdemo.start_server(built), "three.js for the demo")
    yield f"http://127.0.0.1:{server.server_port}"
    server.shutdown()


@pytest.fixture(scope="module")
def chromium():
    return need(browser.session, "headless Chromium").browser


_views: dict[tuple[str, str, bool, str], tuple[dict, np.ndarray]] = {}


def view(chromium, site: str, water: str, backend: str, raw: bool = False, post: str = "none"
         ) -> tuple[dict, np.ndarray]:
    """Load a view (frozen time) and return its state and the three.js canvas as an RGB array."""
    key = (water, backend, raw, post)
    if key not in _views:
        page = chromium.new_page()
        try:
            state = webdemo.load_view(page, site, water, backend, raw=raw, post=post)
            png = page.locator("#three-view").screenshot()
        finally:
            page.close()
        _views[key] = (state, np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int))
    return _views[key]


def canvas(page) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(page.locator("#three-view").screenshot())).convert("RGB")).astype(int)


def magenta_pixels(image: np.ndarray) -> int:
    """Pixels tinted by the canopy's magenta underside (0.9, 0.15, 0.75): red and blue above green.

    Through the water the reflection is mixed with the refracted floor by Fresnel, so the tint is
    faint; sand (red above green, blue below) and sky, grass and water (green above red) do not count.
    """
    below_canopy = image[image.shape[0] // 2:, : image.shape[1] // 2]  # the tree stands left of centre
    r, g, b = below_canopy[..., 0], below_canopy[..., 1], below_canopy[..., 2]
    return int(np.sum((r > g + 5) & (b > g)))


WATER_REGION = (slice(300, 400), slice(20, 620))  # rows/cols of the 640x400 canvas below the far bank


@pytest.mark.parametrize("backend", webdemo.THREE_BACKENDS)
@pytest.mark.parametrize("water", webdemo.WATERS)
def test_view_loads_without_errors_and_reports_itself(chromium, site, water, backend):
    state, image = view(chromium, site, water, backend)
    assert state["errors"] == [] and state["console"] == [], state
    assert state["ready"] and state["backend"] == backend and state["threeRevision"] == "187"
    assert 0 < state["firstFrameMs"] < 120_000
    assert image.std() > 10  # a picture, not a blank canvas


@pytest.mark.parametrize("backend", webdemo.THREE_BACKENDS)
@pytest.mark.parametrize("water", webdemo.WATERS)
def test_water_changes_the_water_region(chromium, site, water, backend):
    _, with_water = view(chromium, site, water, backend)
    _, without = view(chromium, site, "none", backend)
    difference = np.abs(with_water[WATER_REGION] - without[WATER_REGION]).mean()
    assert difference > 20


@pytest.mark.parametrize("backend", webdemo.THREE_BACKENDS)
def test_mirror_shows_the_canopy_underside_and_ssr_does_not(chromium, site, backend):
    _, mirror = view(chromium, site, "mirror", backend)
    _, ssr = view(chromium, site, "ssr", backend)
    _, none = view(chromium, site, "none", backend)
    assert magenta_pixels(none) == 0  # the camera never sees the underside itself
    assert magenta_pixels(mirror) > 500
    assert magenta_pixels(ssr) < 20  # the wrong-side limitation, made visible


@pytest.mark.parametrize("backend", webdemo.THREE_BACKENDS)
@pytest.mark.parametrize("water", ["mirror", "harbour"])
def test_picture_is_stable_across_two_loads(chromium, site, water, backend):
    _, first = view(chromium, site, water, backend)
    page = chromium.new_page()
    try:
        webdemo.load_view(page, site, water, backend, raw=False)
        second = canvas(page)
    finally:
        page.close()
    assert np.array_equal(first, second)


@pytest.mark.parametrize("backend", webdemo.THREE_BACKENDS)
def test_raw_shader_panel_matches_three_by_eye(chromium, site, backend):
    page = chromium.new_page()
    try:
        state = webdemo.load_view(page, site, "mirror", backend, raw=True)
        left = np.asarray(Image.open(io.BytesIO(page.locator("#three-view").screenshot())).convert("RGB")).astype(int)
        right = np.asarray(Image.open(io.BytesIO(page.locator("#raw-view").screenshot())).convert("RGB")).astype(int)
    finally:
        page.close()
    assert state["errors"] == [] and state["console"] == [], state
    assert state["raw"]["language"] == ("wgsl" if backend == "webgpu" else "glsl-es")
    # Same scene textures, same camera, same uniforms. Not bit-exact: three.js's viewport textures hold
    # the canvas's sRGB-encoded colours, the raw panel gets linear render targets. By eye: close.
    assert np.abs(left - right).mean() < 12
    assert magenta_pixels(right) > 500


def test_the_boat_floats_with_the_pose_of_the_emitted_js_module(chromium, site):
    """?water=boat: the boat's pose comes from generated/boat.js; it equals watergraph.sample's."""
    import watergraph as wg
    from watergraph.nodes.buoyancy import hull_water_plane

    state, _ = view(chromium, site, "boat", "webgpu")
    boat = state["boat"]
    assert boat["time"] == webdemo.DEMO_TIME
    expected = wg.sample(hull_water_plane, center_xz=np.array(boat["center"], np.float32), yaw=boat["yaw"],
                         time=boat["time"], amplitude_scale=boat["amplitude"])
    assert np.abs(np.array(boat["pose"]) - expected).max() < 1e-4
    assert abs(boat["pose"][1]) + abs(boat["pose"][2]) > 0.01  # it pitches and rolls, not only bobs


FAR_BANK = (slice(110, 150), slice(300, 620))  # the grassy far bank, right of the tree, above the water


@pytest.mark.parametrize("backend", webdemo.THREE_BACKENDS)
@pytest.mark.parametrize("post", webdemo.POSTS)
def test_the_lake_frame_runs_in_three_render_pipeline(chromium, site, backend, post):
    """MSAA-then-fog and fog-then-FXAA: the emitted chain in RenderPipeline, on both backends; the
    fog pales the distant bank towards the fog colour; the sky (far plane) is not fogged."""
    state, image = view(chromium, site, "ssr", backend, post=post)
    _, plain = view(chromium, site, "ssr", backend)
    assert state["errors"] == [] and state["console"] == [], state
    assert state["ready"] and "fogDensity" in state["postUniforms"]  # camelCase keys in JS
    assert image[FAR_BANK].mean() > plain[FAR_BANK].mean() + 20
    sky = (slice(5, 40), slice(5, 635))
    assert np.abs(image[sky] - plain[sky]).mean() < 1.0


RERENDER = "async () => { window.wgDemo.rerender(); await new Promise((r) => requestAnimationFrame(r)); }"
OPENING = """async () => {
    const THREE = await import('three/webgpu');
    const lid = new THREE.Mesh(new THREE.PlaneGeometry(4.04, 1.44),
        new THREE.MeshBasicNodeMaterial({ color: 0xff00ff, depthTest: false }));
    lid.rotation.x = -Math.PI / 2;
    lid.position.y = 0.45;
    lid.renderOrder = 10;  // after the boat: drawn over it
    window.wgDemoView.harbour.boat.add(lid);
}"""
HARBOUR_STEPS = {  # picture name -> what to change in the page before it (in this order, cumulative)
    "loaded": None,
    "no_wake": "() => { for (const sample of window.wgDemoUniforms.boatPath.array) sample.w = 0; }",
    "no_shore_foam": "() => { for (const sample of window.wgDemoUniforms.boatPath.array) sample.w = 1; "
                     "window.wgDemoUniforms.shoreFoamWidth.value = 0.001; }",
    "no_hull_mask": "() => { window.wgDemoUniforms.shoreFoamWidth.value = 1.2; "
                    "window.wgDemoView.harbour.volume.visible = false; }",
    "dry": "() => { window.wgDemoView.water.visible = false; }",
    "opening": OPENING,
}
_harbour: dict[str, tuple[dict, dict[str, np.ndarray]]] = {}


def harbour_pictures(chromium, site: str, backend: str) -> tuple[dict, dict[str, np.ndarray]]:
    """One page of ?water=harbour at the frozen time, pictured after each of HARBOUR_STEPS."""
    if backend not in _harbour:
        page = chromium.new_page()
        try:
            state = webdemo.load_view(page, site, "harbour", backend, raw=False)
            # where the boat's path (the wake's samples, newest first) is on the canvas, in pixels
            state["trail"] = page.evaluate("""() => {
                const { camera } = window.wgDemoView;
                const canvas = document.getElementById('three-view');
                return window.wgDemoUniforms.boatPath.array.map((sample) => {
                    const p = camera.position.clone().set(sample.x, 0, sample.y).project(camera);
                    return [(p.x + 1) / 2 * canvas.width, (1 - p.y) / 2 * canvas.height];
                });
            }""")
            pictures = {}
            for name, change in HARBOUR_STEPS.items():
                if change is not None:
                    page.evaluate(change)
                    page.evaluate(RERENDER)
                pictures[name] = canvas(page)
        finally:
            page.close()
        _harbour[backend] = (state, pictures)
    return _harbour[backend]


WATER_STEP = 6  # 8-bit steps: see test_no_water_inside_the_boat_and_water_around_it


def shrunk(region: np.ndarray, pixels: int) -> np.ndarray:
    inner = region.copy()
    for _ in range(pixels):
        inner[1:] &= inner[:-1].copy()
        inner[:-1] &= inner[1:].copy()
        inner[:, 1:] &= inner[:, :-1].copy()
        inner[:, :-1] &= inner[:, 1:].copy()
    return inner


@pytest.mark.parametrize("backend", webdemo.THREE_BACKENDS)
def test_no_water_inside_the_boat_and_water_around_it(chromium, site, backend):
    """?water=harbour: the open boat's deck lies below the waterline, so without the hull mask the
    water covers it. Pictures of one page at the frozen time (harbour_pictures): as loaded; with the
    hull volume hidden (an empty mask); with the water hidden (the dry scene); and the opening itself,
    the gunwale's inner rectangle drawn in magenta over everything (less a 2-pixel border). A pixel is
    water where it differs from the dry scene by more than 6/255 in a channel: the mask's pixels are
    left exactly as the opaque pass drew them (alpha 0, blended), measured 0/255 apart, and the water
    that bleeds in without the mask differs by far more (a tint of the sea over the deck)."""
    state, pictures = harbour_pictures(chromium, site, backend)
    assert state["errors"] == [] and state["console"] == [], state
    lid, dry = pictures["opening"], pictures["dry"]
    # magenta after the output transform (216, 0, 205 measured); nothing else in the harbour is near it
    opening = shrunk((lid[..., 0] > 150) & (lid[..., 1] < 60) & (lid[..., 2] > 150), 2)
    water = np.abs(pictures["loaded"] - dry).max(axis=2) > WATER_STEP
    bleeding = np.abs(pictures["no_hull_mask"] - dry).max(axis=2) > WATER_STEP
    print(f"{backend}: opening {int(opening.sum())} px, water inside {int(water[opening].sum())} "
          f"(without the mask {int(bleeding[opening].sum())}), water elsewhere {water[~opening].mean():.1%}")
    assert opening.sum() > 500
    assert bleeding[opening].sum() > 100  # the scene does need the mask
    assert water[opening].sum() == 0
    assert water[~opening].mean() > 0.5  # the sea is drawn everywhere else (below the horizon)


FOAM_STEP = 12  # 8-bit steps of brightening: see test_shore_foam_in_the_harbour


@pytest.mark.parametrize("backend", webdemo.THREE_BACKENDS)
def test_shore_foam_in_the_harbour(chromium, site, backend):
    """?water=harbour: foam along the island's and the bay's shores. Two pictures of one page
    (harbour_pictures): as loaded, and with the shore foam band narrowed to 1 mm of depth (none at
    this resolution). A pixel is shore foam where the first is brighter than the second by more than
    12/255 in every channel: the foam (HDR white, opaque at the waterline) brightens the water it
    covers by far more (measured up to ~100/255 at the waterline), while nothing else differs between
    the two (0/255: the same frozen frame). Shores lie beyond the boat, in the upper half of the
    picture; the few below it are the boat's own waterline, where its hull lies just under the
    surface. Measured: about 5,800 pixels on both backends, 98% in the upper half; required: 300 and 90%."""
    state, pictures = harbour_pictures(chromium, site, backend)
    assert state["errors"] == [] and state["console"] == [], state
    brightening = pictures["loaded"] - pictures["no_shore_foam"]
    foam = brightening.min(axis=2) > FOAM_STEP
    rows = np.nonzero(foam)[0]
    print(f"{backend}: shore foam pixels {int(foam.sum())}, largest brightening {int(brightening.max())}/255, "
          f"{np.mean(rows < foam.shape[0] // 2):.1%} in the upper half")
    assert foam.sum() > 300
    assert np.mean(rows < foam.shape[0] // 2) > 0.9


@pytest.mark.parametrize("backend", webdemo.THREE_BACKENDS)
def test_wake_foam_behind_the_boat(chromium, site, backend):
    """?water=harbour: the boat's wake (nodes/wake.py, fed its course through the boat_path uniform
    array) leaves foam behind it. Two pictures of one page (harbour_pictures): as loaded, and with
    every path sample's strength set to 0 (no wake). A pixel is wake foam where the first is brighter
    by more than 12/255 in every channel, as for the shore foam: the trail's foam (HDR white) covers
    the water, while the wake's small waves alone (6 cm) change its shading by less. Behind the boat:
    within 40 pixels of the projected path from its second sample on (the trail is ~2 m wide and
    widens with age, about 15 to 40 pixels here). Measured: 6,079 pixels on both backends, 99.2% of
    them there; required: 500 pixels and 90%."""
    state, pictures = harbour_pictures(chromium, site, backend)
    assert state["errors"] == [] and state["console"] == [], state
    brightening = pictures["loaded"] - pictures["no_wake"]
    foam = brightening.min(axis=2) > FOAM_STEP
    rows, columns = np.nonzero(foam)
    trail = np.array(state["trail"][1:])  # from the first older sample: behind the boat
    segments = np.linspace(0.0, 1.0, 20)[:, None, None]
    points = (trail[:-1][None] * (1 - segments) + trail[1:][None] * segments).reshape(-1, 2)
    distance = np.hypot(columns[:, None] - points[None, :, 0], rows[:, None] - points[None, :, 1]).min(axis=1)
    near = float(np.mean(distance < 40)) if len(distance) else 0.0
    print(f"{backend}: wake foam pixels {int(foam.sum())}, largest brightening {int(brightening.max())}/255, "
          f"{near:.1%} within 40 px of the path behind the boat")
    assert foam.sum() > 500
    assert near > 0.9
