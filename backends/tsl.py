"""three.js TSL emitter: an ES module whose factory builds the graph out of ``three/tsl`` nodes.

The module imports only what it uses from ``three/tsl`` (pinned: three :data:`THREE_VERSION`) and
exports ``create<GraphName>({ ...inputs } = {})`` returning ``{ colorNode, uniforms }``. Each texture
and builtin input is a parameter whose default is the matching three.js node, so the module drops
into a ``NodeMaterial`` as it is, while a harness can pass its own nodes.

JavaScript conventions: option and uniform keys are camelCase (``uniforms.waveAmplitude``); each
uniform is named in three.js with the graph's name (``.setName('wave_amplitude')``), so three's
generated shaders and its debugging output show it; the factory warns once when the running
three.js revision is not the one the module was tested with. Nothing runs at import time, so an
unused factory is dropped whole by a bundler.

Conventions (see :data:`CONVENTIONS`): three.js normalises both of its backends to WebGPU's: its
``screenUV`` and texture coordinates have their origin at the top-left, so a screen-oriented uv is
flipped once (``wgTextureUv``) before sampling, ``screen_uv`` is ``(screenUV.x, 1 - screenUV.y)``,
and ``view_from_depth`` reads the renderer's clip-space depth convention
(``renderer.coordinateSystem``) when three.js builds the shader. Math is always free-function
calls (``mix(a, b, t)``); only ``.assign`` (loop state), ``.sample``/``.load`` (texture nodes)
and swizzles are member accesses.
"""

from __future__ import annotations

import re
from typing import Any, ClassVar

from watergraph import __version__
from watergraph.dsl import BUILTINS
from watergraph.errors import TargetError
from watergraph.naming import comment_text
from watergraph.ops import OPS
from watergraph.program import Expr, FunctionDef, Let, LoopStmt, Program, Stmt, expr_nodes, walk_exprs
from watergraph.types import Type

from .clike import ARITHMETIC, arithmetic_operand, format_float
from .glsl import _environment

THREE_VERSION = "0.187.0"
CONVENTIONS = {
    "depth_range": "renderer",  # wgViewFromDepth reads renderer.coordinateSystem at build time
    "framebuffer_origin": "top-left",
    "texture_row0": "top",
    "mod": "x - y * floor(x / y), spelled out (TSL mod follows the backend's %)",
    "atan2": "atan(y, x)",
    "select": "select(cond, a, b)",
}
TYPE_NAMES = {"bool": "bool", "int": "int", "float": "float", "vec2": "vec2", "vec3": "vec3", "vec4": "vec4",
              "ivec2": "ivec2", "mat3": "mat3", "mat4": "mat4"}
FREE_CALLS = {
    "add": "add", "sub": "sub", "mul": "mul", "div": "div", "matmul": "mul", "neg": "negate",
    "abs": "abs", "sign": "sign", "floor": "floor", "ceil": "ceil", "fract": "fract", "min": "min", "max": "max",
    "clamp": "clamp", "saturate": "saturate", "mix": "mix", "step": "step", "smoothstep": "smoothstep",
    "sqrt": "sqrt", "inversesqrt": "inverseSqrt", "pow": "pow", "exp": "exp", "exp2": "exp2", "log": "log",
    "log2": "log2", "sin": "sin", "cos": "cos", "tan": "tan", "asin": "asin", "acos": "acos", "atan2": "atan",
    "length": "length", "distance": "distance", "dot": "dot", "cross": "cross", "normalize": "normalize",
    "reflect": "reflect", "refract": "refract", "transpose": "transpose", "lt": "lessThan", "le": "lessThanEqual",
    "gt": "greaterThan", "ge": "greaterThanEqual", "eq": "equal", "ne": "notEqual", "and": "and", "or": "or",
    "not": "not", "select": "select",
}
BUILTIN_DEFAULTS = {
    "screen_uv": ("screenUv", "vec2( screenUV.x, oneMinus( screenUV.y ) )", ["vec2", "screenUV", "oneMinus"]),
    "frag_coord": ("fragCoord", "vec2( screenCoordinate.x, sub( screenSize.y, screenCoordinate.y ) )",
                   ["vec2", "screenCoordinate", "screenSize", "sub"]),
    "resolution": ("resolution", "screenSize", ["screenSize"]),
    "time": ("time", "threeTime", ["time as threeTime"]),
    "view_position": ("viewPosition", "positionView", ["positionView"]),
    "view_normal": ("viewNormal", "normalView", ["normalView"]),
    "camera_near": ("cameraNear", "threeCameraNear", ["cameraNear as threeCameraNear"]),
    "camera_far": ("cameraFar", "threeCameraFar", ["cameraFar as threeCameraFar"]),
    "projection": ("projection", "cameraProjectionMatrix", ["cameraProjectionMatrix"]),
    "inverse_projection": ("inverseProjection", "cameraProjectionMatrixInverse", ["cameraProjectionMatrixInverse"]),
    "view": ("viewMatrix", "cameraViewMatrix", ["cameraViewMatrix"]),
    "inverse_view": ("inverseView", "cameraWorldMatrix", ["cameraWorldMatrix"]),
    "camera_position": ("cameraPosition", "threeCameraPosition", ["cameraPosition as threeCameraPosition"]),
}
TEXTURE_ROLE_DEFAULTS = {
    "scene_color": ("viewportSharedTexture()", ["viewportSharedTexture"]),
    "scene_depth": ("viewportDepthTexture()", ["viewportDepthTexture"]),
}


def camel_case(name: str) -> str:
    head, *rest = name.split("_")
    return head + "".join(part[:1].upper() + part[1:] for part in rest)


def uniform_key(name: str) -> str:
    """The key of a uniform in the factory's returned ``uniforms`` (and in the ``.d.ts``): camelCase,
    as JavaScript APIs spell keys; the Python side keeps the graph's own name."""
    return camel_case(name)


def factory_name(graph_name: str) -> str:
    words = re.sub(r"[^A-Za-z0-9]+", "_", graph_name).strip("_").split("_")
    return "create" + "".join(w[:1].upper() + w[1:] for w in words if w)


class TslEmitter:
    target: ClassVar[str] = "tsl"
    file_suffix: ClassVar[str] = ".tsl.js"
    conventions: ClassVar[dict[str, str]] = CONVENTIONS

    def __init__(self, program: Program) -> None:
        self.program = program
        self.imports: set[str] = set()
        self.three_imports: set[str] = set()
        self.helpers: dict[str, str] = {}
        self.loop_depth = 0
        self.function_builtins = per_pixel_builtins_by_function(program)

    @classmethod
    def implemented_ops(cls) -> set[str]:
        return set(FREE_CALLS) | {
            "const", "uniform", "texture", "builtin", "param", "loop_index", "loop_state", "loop", "loop_out",
            "call", "swizzle", "splat", "construct", "matrix", "to_float", "to_int", "mod", "sample",
            "sample_level", "load", "texture_size", "view_from_depth",
        }

    def use(self, *names: str) -> None:
        self.imports.update(names)

    # --- expressions -------------------------------------------------------------------------------

    def type_ctor(self, type_: Type) -> str:
        name = TYPE_NAMES.get(type_.name)
        if name is None:
            raise TargetError(f"type {type_} has no TSL constructor", expected="a value type", found=str(type_))
        self.use(name)
        return name

    def literal(self, type_: Type, values: tuple[Any, ...], e: Expr | None = None) -> str:
        for v in values:
            if (isinstance(v, float) and v != v) or (isinstance(v, float) and abs(v) == float("inf")):
                raise TargetError("a non-finite constant cannot be written in tsl", op="const",
                                  label=e.label if e else None, location=e.loc if e else None,
                                  expected="a finite float", found=str(v))
        if type_.kind == "matrix":
            # three builds a constant matrix with new Matrix3/Matrix4(...), which reads its arguments
            # row by row (like .set()); the IR stores columns, so transpose here.
            n = type_.size
            values = tuple(values[col * n + row] for row in range(n) for col in range(n))
        if type_.scalar == "bool":
            parts = ["true" if v else "false" for v in values]
        elif type_.scalar == "int":
            parts = [str(int(v)) for v in values]
        else:
            parts = [format_float(v) for v in values]
        if type_.kind == "vector" and len(set(values)) == 1:
            parts = parts[:1]
        return f"{self.type_ctor(type_)}( {', '.join(parts)} )"

    def call(self, name: str, args: list[str]) -> str:
        self.use(name)
        return f"{name}( {', '.join(args)} )"

    def expr(self, e: Expr) -> str:
        op = e.op
        if op == "ref":
            assert e.temp is not None
            return e.temp.name
        if op == "const":
            return self.literal(e.type, e.attrs[0], e)
        if op == "uniform":
            return e.attrs[0]
        if op == "builtin":
            return BUILTIN_DEFAULTS[e.attrs[0]][0]
        if op == "texture":
            return camel_case(e.attrs[0])
        if op in ARITHMETIC:
            left, right = e.args
            args = [self.expr(arithmetic_operand(left, right)), self.expr(arithmetic_operand(right, left))]
        else:
            args = [self.expr(a) for a in e.args]
        if op == "call":
            extra = [BUILTIN_DEFAULTS[b][0] for b in self.function_builtins.get(e.attrs[0].name, ())]
            return f"{e.attrs[0].name}( {', '.join(args + extra)} )"
        if op == "swizzle":
            letters = "".join("xyzw"[i] for i in e.attrs[0])
            return f"{args[0]}.{letters}"
        if op in ("splat", "construct", "matrix", "to_float", "to_int"):
            return f"{self.type_ctor(e.type)}( {', '.join(args)} )"
        if op == "mod":
            x, y = args
            return self.call("sub", [x, self.call("mul", [y, self.call("floor", [self.call("div", [x, y])])])])
        if op in ("sample", "sample_level"):
            return self.print_sample(e, args)
        if op == "load":
            self.helpers["load"] = LOAD_HELPER
            self.use("ivec2", "clamp", "textureSize", "sub")
            value = f"wgTexelAt( {args[0]}, {args[1]} )"
            return f"{value}.x" if e.args[0].type.name == "depth2d" else value
        if op == "texture_size":
            return self.call("vec2", [self.call("textureSize", [args[0]])])
        if op == "view_from_depth":
            self.helpers["view_from_depth"] = VIEW_FROM_DEPTH_HELPER
            self.use("Fn", "vec4", "sub", "mul", "div")
            self.three_imports.add("WebGPUCoordinateSystem")
            return f"wgViewFromDepth( {args[0]}, {args[1]}, {args[2]} )"
        name = FREE_CALLS.get(op)
        if name is None:
            raise TargetError(f"op '{op}' cannot be expressed in tsl", op=op, label=e.label, location=e.loc,
                              expected="an op the TSL emitter implements", found=OPS[op].doc if op in OPS else op)
        return self.call(name, args)

    def print_sample(self, e: Expr, args: list[str]) -> str:
        if e.args[0].type.name == "depth2d":
            self.helpers["depth"] = DEPTH_HELPER
            self.use("ivec2", "vec2", "floor", "clamp", "textureSize", "sub", "mul")
            return f"wgDepthAt( {args[0]}, {args[1]} )"
        self.helpers["uv"] = UV_HELPER
        self.use("vec2", "oneMinus")
        sampled = f"{args[0]}.sample( wgTextureUv( {args[1]} ) )"
        if e.op == "sample_level":
            return f"{sampled}.level( {args[2]} )"
        return sampled

    # --- statements --------------------------------------------------------------------------------

    def block(self, stmts: list[Stmt], indent: str) -> list[str]:
        lines: list[str] = []
        for stmt in stmts:
            if isinstance(stmt, Let):
                self.use("Const")
                lines.append(f"{indent}const {stmt.temp.name} = Const( {self.expr(stmt.value)}, "
                             f"'{stmt.temp.name}' );")
            else:
                lines.extend(self.loop(stmt, indent))
        return lines

    def loop(self, stmt: LoopStmt, indent: str) -> list[str]:
        self.use("Var", "Loop", "int")
        where = f"at {stmt.loc}" if stmt.loc else ""
        lines = [f"{indent}// loop '{comment_text(stmt.label or 'loop')}' {comment_text(where)}: at most "
                 f"{stmt.count} iterations"]
        for state, init in zip(stmt.states, stmt.inits, strict=True):
            lines.append(f"{indent}const {state.name} = Var( {self.expr(init)}, '{state.name}' );")
        index = stmt.index.name
        lines.append(f"{indent}Loop( {{ start: int( 0 ), end: int( {stmt.count} ), type: 'int', condition: '<', "
                     f"name: '{index}' }}, ( {{ {index} }} ) => {{")
        inner = indent + "\t"
        self.loop_depth += 1
        lines.extend(self.block(stmt.body, inner))
        for state, update in zip(stmt.states, stmt.updates, strict=True):
            if update.op == "ref" and update.temp is state:
                continue
            lines.append(f"{inner}{state.name}.assign( {self.expr(update)} );")
        if stmt.stop is not None:
            self.use("If", "Break")
            lines.append(f"{inner}If( {self.expr(stmt.stop)}, () => {{")
            lines.append(f"{inner}\tBreak();")
            lines.append(f"{inner}}} );")
        self.loop_depth -= 1
        lines.append(f"{indent}}} );")
        return lines

    def function_block(self, function: FunctionDef) -> dict[str, Any]:
        self.use("Fn")
        body = self.block(function.body, "\t\t\t")
        result = self.expr(function.result)
        extra = [(BUILTIN_DEFAULTS[b][0], BUILTINS[b]) for b in self.function_builtins.get(function.name, ())]
        params = [(p.name, p.type) for p in function.params] + extra
        inputs = ", ".join(f"{{ name: '{name}', type: '{TYPE_NAMES[type_.name]}' }}" for name, type_ in params)
        layout = f"{{ name: '{function.name}', type: '{TYPE_NAMES[function.return_type.name]}', inputs: [ {inputs} ] }}"
        origin = f" (defined at {function.loc})" if function.loc else ""
        doc = f": {function.doc.strip().splitlines()[0]}" if function.doc else ""
        return {
            "comment": comment_text(f"{function.label}{origin}{doc}"),
            "name": function.name,
            "params": ", ".join(name for name, _ in params),
            "body": body,
            "result": result,
            "layout": layout,
        }

    def emit(self) -> str:
        program = self.program
        self.use("Fn")
        functions = [self.function_block(f) for f in program.functions]
        main_body = self.block(program.body, "\t\t")
        result = self.expr(program.result)
        params = []
        for texture in program.textures:
            role = _texture_role(texture.name, texture.kind)
            default = "null"
            if role is not None:
                default, needed = TEXTURE_ROLE_DEFAULTS[role]
                self.use(*needed)
            params.append({"name": camel_case(texture.name), "default": default,
                           "comment": comment_text(f"{texture.kind} texture node" +
                                                   (f": {texture.doc}" if texture.doc else ""))})
        for builtin in program.builtins:
            name, default, needed = BUILTIN_DEFAULTS[builtin]
            self.use(*needed)
            params.append({"name": name, "default": default, "comment": comment_text(f"builtin {builtin}")})
        uniforms = []
        keys: dict[str, str] = {}
        for u in program.uniforms:
            if uniform_key(u.name) in keys:
                raise TargetError(f"uniforms '{keys[uniform_key(u.name)]}' and '{u.name}' have the same JavaScript key",
                                  op="uniform", label=u.name, expected="names that differ in camelCase",
                                  found=uniform_key(u.name))
            keys[uniform_key(u.name)] = u.name
            self.use("uniform")
            value = self.literal(u.type, u.default)
            doc = comment_text("; ".join(x for x in (u.doc, f"range {u.range[0]:g}..{u.range[1]:g}"
                                                      if u.range else "") if x))
            uniforms.append({"name": u.name, "key": uniform_key(u.name), "value": value, "comment": doc})
        required = [camel_case(t.name) for t in program.textures if _texture_role(t.name, t.kind) is None]
        repeat = [camel_case(t.name) for t in program.textures if t.wrap == "repeat"]
        self.three_imports.add("REVISION")
        if repeat:
            self.three_imports.add("RepeatWrapping")
        header = [comment_text(line) for line in (
            f"watergraph {__version__}: graph '{program.name}'" + (f" from {program.loc}" if program.loc else ""),
            f"target: three.js TSL, three {THREE_VERSION} (r{THREE_VERSION.split('.')[1]}). Generated code: "
            "edit the Python graph, not this file.",
            *( [program.doc.strip().splitlines()[0]] if program.doc else []),
        )]
        return _environment.get_template("tsl.js.j2").render(
            header=header,
            imports=sorted(self.imports),
            three_imports=sorted(self.three_imports),
            three_version=THREE_VERSION,
            three_revision=THREE_VERSION.split(".")[1],
            factory=factory_name(program.name),
            graph_name=comment_text(program.name),
            params=params,
            required=required,
            repeat=repeat,
            uniforms=uniforms,
            helpers=[self.helpers[k] for k in sorted(self.helpers)],
            functions=functions,
            main_body=main_body,
            result=result,
        )


PER_PIXEL_BUILTINS = ("screen_uv", "frag_coord", "view_position", "view_normal")


def per_pixel_builtins_by_function(program: Program) -> dict[str, list[str]]:
    """Per-pixel builtins each function reads, itself or through the functions it calls.

    three.js turns a ``Fn`` with a layout into a real shader function, and on WebGPU a fragment
    builtin or varying (``screenUV``, ``positionView``) exists only in the entry point: read inside
    such a function it silently becomes zero. So these builtins are passed in as extra trailing
    parameters, named like the factory's own parameters (which they shadow).
    """
    needs: dict[str, list[str]] = {}
    for function in program.functions:  # callees come before their callers
        found: set[str] = set()
        for root in [*walk_exprs(function.body), function.result]:
            for node in expr_nodes(root):
                if node.op == "builtin" and node.attrs[0] in PER_PIXEL_BUILTINS:
                    found.add(node.attrs[0])
                elif node.op == "call":
                    found.update(needs.get(node.attrs[0].name, ()))
        needs[function.name] = sorted(found)
    return needs


def _texture_role(name: str, kind: str) -> str | None:
    """Which three.js built-in feeds a texture input by default: by name, scene_color / scene_depth."""
    if name == "scene_color" and kind == "color":
        return "scene_color"
    if name == "scene_depth" and kind == "depth":
        return "scene_depth"
    return None


UV_HELPER = """// screen-oriented uv (origin bottom-left) to three.js texture coordinates (origin top-left).
const wgTextureUv = ( uv ) => vec2( uv.x, oneMinus( uv.y ) );"""
DEPTH_HELPER = """// Depth is read at the nearest texel, clamped to the edge (never filtered). The texel is found from
// the bottom-left-origin uv and its row then flipped, exactly as the GLSL and WGSL output do.
const wgDepthAt = ( depthMap, uv ) => {
	const size = ivec2( textureSize( depthMap ) );
	const texel = clamp( ivec2( floor( mul( uv, vec2( size ) ) ) ), ivec2( 0 ), sub( size, 1 ) );
	return depthMap.load( ivec2( texel.x, sub( sub( size.y, 1 ), texel.y ) ) ).x;
};"""
LOAD_HELPER = """// Texel fetch at bottom-left-origin coordinates, clamped to the edge.
const wgTexelAt = ( map, texel ) => {
	const size = ivec2( textureSize( map ) );
	const clamped = clamp( texel, ivec2( 0 ), sub( size, 1 ) );
	return map.load( ivec2( clamped.x, sub( sub( size.y, 1 ), clamped.y ) ) );
};"""


VIEW_FROM_DEPTH_HELPER = """// The renderer's clip-space depth convention, read when three.js builds the shader:
// on WebGPU the NDC z is the depth itself, on WebGL it is depth * 2 - 1 (as in the GLSL and WGSL).
// Pure: a bundler drops it with the factory when the factory is unused.
const wgViewFromDepth = /*#__PURE__*/ Fn( ( [ uv, depth, inverseProjection ], builder ) => {
	const ndcZ = builder.renderer.coordinateSystem === WebGPUCoordinateSystem ? depth : sub( mul( depth, 2.0 ), 1.0 );
	const view = mul( inverseProjection, vec4( sub( mul( uv, 2.0 ), 1.0 ), ndcZ, 1.0 ) );
	return div( view.xyz, view.w );
} );"""


def emit_tsl(program: Program) -> str:
    return TslEmitter(program).emit()
