"""The chain emitter: one shader per pass for every target, the chain description, a three.js module.

Each pass of a :class:`~watergraph.frame.Frame` is an ordinary graph compiled by the ordinary
single-graph pipeline and emitted by the ordinary emitters, so nothing here prints shader code.
What this adds is the frame around them:

* ``<frame>.frame.json``: :meth:`Frame.description` plus, per pass, the file each target's shader is in;
* ``<frame>.frame.tsl.js``: an ES module for three.js r187 whose ``create<Frame>Frame()`` wires the
  passes' TSL factories together (each later pass reads the previous one through
  ``convertToTexture`` into an RGBA8 target, as the description's ``rgba8unorm`` says), to be set as
  a ``RenderPipeline``'s ``outputNode``::

      const pipeline = new THREE.RenderPipeline( renderer );
      const scenePass = pass( scene, camera );
      const frame = createLakeFrame( { camera, start: 'depth_fog', input: scenePass.getTextureNode(),
                                       targets: { scene_depth: scenePass.getTextureNode( 'depth' ) } } );
      pipeline.outputNode = frame.outputNode;

  ``start`` names the first pass to run (the water pass is usually the scene's own material);
  ``input`` is then the colour that pass reads as ``frame_color``. Camera builtins are bound to
  ``camera`` (a post-process quad is drawn with a camera of its own). A uniform is one value of the
  frame however many passes declare it (the description has one table): ``frame.uniforms`` holds
  the node of the first pass that runs, and the later passes' nodes follow it at every render.
"""

from __future__ import annotations

import json
from typing import Any

from watergraph.frame import PREVIOUS_COLOR, Frame
from watergraph.naming import comment_text, file_stem, js_string
from watergraph.passes import compile_graph
from watergraph.program import Program
from watergraph.version import __version__

from .registry import TARGETS, program_files
from .tsl import BUILTIN_DEFAULTS, THREE_VERSION, camel_case, factory_name, uniform_keys
from .tsl_helpers import STRICT_UNIFORMS_HELPER

TAB = "\t"
CAMERA_BINDINGS = {
    "projection": "uniform( camera.projectionMatrix )",
    "inverse_projection": "uniform( camera.projectionMatrixInverse )",
    "view": "uniform( camera.matrixWorldInverse )",
    "inverse_view": "uniform( camera.matrixWorld )",
    "camera_position": "uniform( camera.position )",
    "camera_near": "reference( 'near', 'float', camera )",
    "camera_far": "reference( 'far', 'float', camera )",
}
"""The factory arguments a post-process pass gets from the scene's camera (three.js builtins would
name the quad's camera)."""


def pass_stem(frame: Frame, index: int) -> str:
    return f"{file_stem(frame.name)}.{index}.{file_stem(frame.passes[index].graph.name)}"


def emit_frame(frame: Frame, programs: list[Program] | None = None) -> dict[str, str]:
    """Every file of the frame, by file name (nothing is written)."""
    programs = programs or [compile_graph(p.graph) for p in frame.passes]
    files: dict[str, str] = {}
    shaders: list[dict[str, str]] = []
    for index, program in enumerate(programs):
        stem = pass_stem(frame, index)
        # every target's shader, and the declarations the pass module's JSDoc imports its types from
        files.update({stem + suffix: text for suffix, text in program_files(program, stem=stem).items()})
        shaders.append({name: stem + target.suffix for name, target in TARGETS.items()})
    description = frame.description()
    for entry, by_target in zip(description["passes"], shaders, strict=True):
        entry["shaders"] = by_target
    stem = file_stem(frame.name)
    files[f"{stem}.frame.json"] = json.dumps(description, indent=2) + "\n"
    files[f"{stem}.frame.tsl.js"] = emit_frame_tsl(frame, programs, description)
    return files


def frame_factory_name(frame_name: str) -> str:
    return factory_name(frame_name) + "Frame"


def emit_frame_tsl(frame: Frame, programs: list[Program], description: dict[str, Any]) -> str:
    """The three.js module that chains the passes' TSL factories (see the module docstring).

    Typed for ``tsc --checkJs`` by its JSDoc: each pass's result is ``ReturnType`` of its factory
    (whose ``.tsl.d.ts`` is beside it), the texture a pass reads is a ``TextureNode`` (the previous
    pass's colour through ``convertToTexture``, or ``input``), and the last pass always runs, so
    ``outputNode`` is its colour node."""
    lines = [
        f"// {comment_text(f'watergraph {__version__}: frame {frame.name!r}, {len(frame.passes)} passes')}",
        f"// target: three.js TSL, three {THREE_VERSION}, for RenderPipeline. Generated code: edit the Python "
        "graphs, not this file.",
        "",
        "import { UnsignedByteType } from 'three';",
        "import { convertToTexture, reference, uniform } from 'three/tsl';",
    ]
    factories = []
    for index, program in enumerate(programs):
        factory = factory_name(program.name)
        alias = f"pass{index}"
        lines.append(f"import {{ {factory} as {alias} }} from './{pass_stem(frame, index)}.tsl.js';")
        factories.append(alias)
    names = [p.graph.name for p in frame.passes]
    pass_types = "; ".join(f"{json.dumps(name)}?: ReturnType<typeof {alias}>"
                           for name, alias in zip(names, factories, strict=True))
    sharing = frame_uniforms(programs)
    uniform_types = "; ".join(
        f"{json.dumps(key)}?: ReturnType<typeof {factories[owners[0][0]]}>['uniforms'][{json.dumps(owners[0][1])}]"
        for key, owners in sharing.items())
    lines += [
        "/** @import { Camera } from 'three' */",
        "/** @import { Node, TextureNode } from 'three/webgpu' */",
        "",
        "/** The chain description (targets, formats, order), as in the .frame.json file. */",
        f"export const FRAME = {json.dumps(description, indent=TAB, sort_keys=True)};",
        "",
        "/**",
        f" * Builds the frame '{comment_text(frame.name)}'. `targets` maps application target names to texture",
        " * nodes; `start` (a pass name) skips the passes before it, `input` being the colour it reads as",
        " * frame_color; `camera` binds the camera builtins. Returns the last pass's colour node",
        " * (`outputNode`, for RenderPipeline.outputNode), each pass's { colorNode, uniforms }, and the",
        " * frame's uniforms: one node per name, which every running pass that declares it follows.",
        " *",
        " * @param {object} [options]",
        " * @param {Record<string, TextureNode>} [options.targets] the application's render targets, by name",
        " * @param {Camera | null} [options.camera] the camera whose matrices the passes read",
        " * @param {string | null} [options.start] the first pass to run",
        " * @param {TextureNode | null} [options.input] the colour that pass reads as frame_color",
        f" * @returns {{{{ outputNode: Node<'vec4'>, passes: {{ {pass_types} }}, uniforms: {{ {uniform_types} }} }}}}",
        " */",
        f"export function {frame_factory_name(frame.name)}( {{ targets = {{}}, camera = null, start = null, "
        "input = null } = {} ) {",
        "",
        "\t/** @type {( name: string ) => TextureNode} */",
        "\tconst need = ( name ) => {",
        "",
        "\t\tif ( ! targets[ name ] ) throw new Error( `frame: the target '${ name }' is required` );",
        "\t\treturn targets[ name ];",
        "",
        "\t};",
        "\tconst cameraInputs = camera === null ? {} : {",
    ]
    for builtin, binding in CAMERA_BINDINGS.items():
        lines.append(f"\t\t{BUILTIN_DEFAULTS[builtin][0]}: {binding},")
    lines += [
        "\t};",
        f"\tconst order = {json.dumps(names)};",
        "\tconst first = start === null ? 0 : order.indexOf( start );",
        "\tif ( first < 0 ) throw new Error( `frame: no pass named ${ start }` );",
        "\t/** @type {TextureNode | null} */",
        "\tlet previous = input;",
        "\t/** @type {() => TextureNode} */",
        "\tconst frameColor = () => {",
        "",
        "\t\tif ( previous === null ) throw new Error( 'frame: `input` is required when `start` is given' );",
        "\t\treturn previous;",
        "",
        "\t};",
        f"\t/** @type {{{{ {pass_types} }}}} */",
        "\tconst passes = {};",
    ]
    last = len(frame.passes) - 1
    for index, (frame_pass, program) in enumerate(zip(frame.passes, programs, strict=True)):
        arguments = []
        for texture in program.textures:
            if texture.name == PREVIOUS_COLOR:
                arguments.append(f"{camel_case(texture.name)}: frameColor()")
            else:
                arguments.append(f"{camel_case(texture.name)}: need( {json.dumps(frame_pass.reads[texture.name])} )")
        call = f"{factories[index]}( {{ ...cameraInputs, {', '.join(arguments)} }} )" if arguments else \
            f"{factories[index]}( {{ ...cameraInputs }} )"
        key = json.dumps(frame_pass.graph.name)
        if index == last:  # always runs (start names one of the passes): its colour is the output
            lines += [f"\tconst output = {call};", f"\tpasses[ {key} ] = output;"]
            break
        lines += [
            f"\tif ( first <= {index} ) {{",
            "",
            f"\t\tconst result = {call};",
            f"\t\tpasses[ {key} ] = result;",
            "\t\t// the next pass samples this one at arbitrary uvs: render it to a texture first, an RGBA8",
            "\t\t// one as the description says (three's default, half float, keeps what RGBA8 would clamp)",
            "\t\tprevious = convertToTexture( result.colorNode, null, null, { type: UnsignedByteType } );",
            "",
            "\t}",
        ]
    arrays = {u.name for program in programs for u in program.uniforms if u.type.kind == "array"}
    keys = frame_uniform_keys(programs)
    helpers = {"sharedArray" if name in arrays else "sharedValue" for name in keys}
    lines.append("\tconst uniforms = {" if keys else "\tconst uniforms = {};")
    for name, key in sorted(keys.items(), key=lambda item: item[1]):
        helper = "sharedArray" if name in arrays else "sharedValue"
        nodes = ", ".join(f"passes[ {json.dumps(names[i])} ]?.uniforms[ {json.dumps(k)} ]" for i, k in sharing[key])
        lines.append(f"\t\t{json.dumps(key)}: {helper}( [ {nodes} ] ),")
    lines += [
        *(["\t};"] if keys else []),
        f"\treturn {{ outputNode: output.colorNode, passes, uniforms: wgStrictUniforms( uniforms, "
        f"{js_string(frame_factory_name(frame.name))} ) }};",
        "",
        "}",
        *(SHARED_HELPERS[name].rstrip("\n") for name in sorted(helpers)),
        "",
        STRICT_UNIFORMS_HELPER,  # frame.uniforms refuses unknown keys, as each pass's uniforms do
        "",
    ]
    return "\n".join(lines)


_SHARED_COMMENT = """
// A uniform several passes declare: the node of the first pass that runs, which each later pass's
// node follows at every render"""
SHARED_HELPERS = {
    "sharedValue": _SHARED_COMMENT + """ (its value).
/**
 * @template {{ value: unknown; onRenderUpdate( callback: () => unknown ): unknown }} T
 * @param {( T | undefined )[]} nodes
 * @returns {T | undefined}
 */
function sharedValue( nodes ) {

	const [ first, ...others ] = nodes.filter( ( node ) => node !== undefined );
	for ( const node of others ) node.onRenderUpdate( () => first.value );
	return first;

}
""",
    "sharedArray": _SHARED_COMMENT + """ (its array of elements).
/**
 * @template {{ array: unknown; onRenderUpdate( callback: () => unknown ): unknown }} T
 * @param {( T | undefined )[]} nodes
 * @returns {T | undefined}
 */
function sharedArray( nodes ) {

	const [ first, ...others ] = nodes.filter( ( node ) => node !== undefined );
	for ( const node of others ) node.onRenderUpdate( () => { node.array = first.array; } );
	return first;

}
""",
}


def frame_uniform_keys(programs: list[Program]) -> dict[str, str]:
    """Each uniform name of the frame's passes -> its key in ``frame.uniforms`` (as a pass's keys)."""
    return uniform_keys(sorted({u.name for program in programs for u in program.uniforms}))


def frame_uniforms(programs: list[Program]) -> dict[str, list[tuple[int, str]]]:
    """The frame's uniforms by their key in ``frame.uniforms``: each with the passes that declare it,
    in order, and its key in each pass's own ``uniforms``."""
    frame_keys = frame_uniform_keys(programs)
    owners: dict[str, list[tuple[int, str]]] = {key: [] for key in frame_keys.values()}
    for index, program in enumerate(programs):
        keys = uniform_keys([u.name for u in program.uniforms])
        for u in program.uniforms:
            owners[frame_keys[u.name]].append((index, keys[u.name]))
    return owners


__all__ = ["emit_frame", "emit_frame_tsl", "frame_factory_name", "frame_uniform_keys", "frame_uniforms",
           "pass_stem"]
