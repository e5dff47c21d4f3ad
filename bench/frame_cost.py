"""The lake frame's cost: per pass, texture reads and loop iterations (from the program) and the
emitted size per target; then, in three.js r187 (headless Chromium, SwiftShader WebGPU and WebGL2),
the time of the post-process chain at 1024x768 against three.js's own ``fxaa()`` node on the same
frame. Figures are printed, never asserted.

The timed chains, each a ``RenderPipeline`` over one single-sampled ``pass( scene, camera )`` of the
demo scene with the SSR water:
  A: the scene pass -> the emitted fog -> the emitted FXAA graph (the lake frame after its water);
  B: the scene pass -> the emitted fog -> three.js's ``fxaa()``.
  C: the scene pass -> the emitted fog (no anti-aliasing), so that A - C and B - C are the FXAA passes.
Each renders ``--frames`` frames after a warm-up, then waits for the GPU (WebGPU: the queue's
``onSubmittedWorkDone``; WebGL2: a one-pixel ``readPixels``); the figure is the best of ``--repeats``
runs, and the ratio is A / B from the same page and run.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "examples"))
sys.path.insert(0, str(ROOT / "bench"))

import lake_frame  # noqa: E402
from shader_cost import costs  # noqa: E402

import watergraph as wg  # noqa: E402
from watergraph.backends.registry import TARGETS  # noqa: E402

TIMING = """async ( { frames, repeats } ) => {
	const THREE = await import( 'three/webgpu' );
	const { pass } = await import( 'three/tsl' );
	const { fxaa } = await import( '/three/examples/jsm/tsl/display/FXAANode.js' );
	const { createLakeFrame } = await import( './generated/lake.frame.tsl.js' );
	const { renderer, scene, camera } = window.wgDemoView;
	renderer.setAnimationLoop( null );
	renderer.setSize( 1024, 768, false );
	camera.aspect = 1024 / 768;
	camera.updateProjectionMatrix();
	const make = ( which ) => {
		const pipeline = new THREE.RenderPipeline( renderer );
		const scenePass = pass( scene, camera );
		const frame = createLakeFrame( { camera, start: 'lake_fog', input: scenePass.getTextureNode(),
			targets: { scene_depth: scenePass.getTextureNode( 'depth' ) } } );
		const fog = frame.passes.lake_fog.colorNode;
		pipeline.outputNode = which === 'ours' ? frame.outputNode : which === 'three' ? fxaa( fog ) : fog;
		return pipeline;
	};
	const finish = async () => {
		if ( renderer.backend.isWebGPUBackend ) await renderer.backend.device.queue.onSubmittedWorkDone();
		else renderer.getContext().readPixels( 0, 0, 1, 1, 0x1908, 0x1401, new Uint8Array( 4 ) );  // RGBA8
	};
	const time = async ( pipeline ) => {
		pipeline.render(); pipeline.render(); await finish();  // warm-up: build and compile
		let best = Infinity;
		for ( let r = 0; r < repeats; r ++ ) {
			const start = performance.now();
			for ( let i = 0; i < frames; i ++ ) pipeline.render();
			await finish();
			best = Math.min( best, ( performance.now() - start ) / frames );
		}
		return best;
	};
	const a = await time( make( 'ours' ) ), b = await time( make( 'three' ) ), c = await time( make( 'fog' ) );
	return { a, b, c, backend: renderer.backend.isWebGPUBackend ? 'webgpu' : 'webgl2' };
}"""


def print_costs() -> None:
    for frame_pass in lake_frame.lake_frame.passes:
        program = wg.compile_graph(frame_pass.graph)
        (depth, colour, iterations), _ = costs(program)
        sizes = ", ".join(f"{name} {len(target.emit(program).encode()):,} B" for name, target in TARGETS.items())
        print(f"{frame_pass.graph.name}: {depth} depth + {colour} colour reads, {iterations} loop iterations at most; "
              f"emitted {sizes}")


def time_three(frames: int, repeats: int) -> None:
    from watergraph import webdemo
    from watergraph.harness.browser import session, shutdown_browser

    site = webdemo.build_site(ROOT / "examples")
    server = webdemo.start_server(site)
    origin = f"http://127.0.0.1:{server.server_port}"
    try:
        browser = session().browser
        for backend in webdemo.THREE_BACKENDS:
            page = browser.new_page()
            try:
                state = webdemo.load_view(page, origin, "ssr", backend, raw=False, post="fxaa")
                if state["errors"]:
                    print(f"three.js {backend}: the demo failed: {state['errors'][0]}")
                    continue
                result = page.evaluate(TIMING, {"frames": frames, "repeats": repeats})
                print(f"three.js {result['backend']} 1024x768 (SwiftShader): scene + fog + watergraph FXAA "
                      f"{result['a']:.1f} ms/frame, scene + fog + three.js fxaa() {result['b']:.1f} ms/frame, "
                      f"ratio {result['a'] / result['b']:.2f}; without anti-aliasing {result['c']:.1f} ms/frame, "
                      f"so the FXAA passes alone {result['a'] - result['c']:.1f} vs {result['b'] - result['c']:.1f} ms "
                      f"(best of {repeats} x {frames} frames)")
            finally:
                page.close()
    finally:
        server.shutdown()
        shutdown_browser()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--frames", type=int, default=5)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-browser", action="store_true")
    args = parser.parse_args()
    print_costs()
    if not args.no_browser:
        time_three(args.frames, args.repeats)


if __name__ == "__main__":
    main()
