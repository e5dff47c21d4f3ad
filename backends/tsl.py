"""three.js TSL emitter: an ES module whose factory builds the graph out of ``three/tsl`` nodes.

The module imports only what it uses from ``three/tsl`` (pinned: three :data:`THREE_VERSION`) and
exports ``create<GraphName>({ ...inputs } = {})`` returning ``{ colorNode, uniforms }``. Each texture
and builtin input is a parameter whose default is the matching three.js node, so the module drops
into a ``NodeMaterial`` as it is, while a harness can pass its own nodes.

JavaScript conventions: option and uniform keys are camelCase (``uniforms.waveAmplitude``); each
uniform is named in three.js after the graph's name (``.setName('wg_wave_amplitude')``), so three's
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
from collections import Counter
from typing import Any, ClassVar

from watergraph import __version__
from watergraph.dsl import BUILTINS
from watergraph.errors import TargetError
from watergraph.naming import Namer, comment_text, js_string
from watergraph.ops import OPS
from watergraph.program import Expr, FunctionDef, Let, LoopStmt, Program, Stmt, expr_nodes, walk_exprs
from watergraph.types import MAT2, VEC4, Type, vector_of

from .clike import ARITHMETIC, arithmetic_operands, format_float, inlined_comment, int_literal_text
from .glsl import _environment
from .packing_helpers import TSL_NAMES

TEXTURE_READS = frozenset({"sample", "sample_level", "load"})

THREE_VERSION = "0.187.0"
THREE_REVISION = THREE_VERSION.split(".")[1]
THREE_UNIFORM_PREFIX = "wg_"
"""Each uniform is named ``wg_<graph name>`` in three.js (``.setName``): its shaders show the graph's
names, and never clash with three's own identifiers (``fragColor``, ``cameraNear``, ``u_cameraIndex``),
which three does not rename. Graph input names cannot start with ``wg_``."""
CONVENTIONS = {
    "depth_range": "renderer",  # wgViewFromDepth reads renderer.coordinateSystem at build time
    "framebuffer_origin": "top-left",
    "texture_row0": "top",
    "mod": "wgMod(x, y) = x - y * floor(x / y); TSL mod follows the backend's %",
    "atan2": "atan(y, x)",
    "select": "select(cond, a, b)",
}
TYPE_NAMES = {"bool": "bool", "int": "int", "float": "float", "vec2": "vec2", "vec3": "vec3", "vec4": "vec4",
              "ivec2": "ivec2", "mat2": "mat2", "mat3": "mat3",
              "mat4": "mat4", "uint": "uint", "ivec3": "ivec3", "ivec4": "ivec4", "uvec2": "uvec2", "uvec3": "uvec3",
              "uvec4": "uvec4"}
FREE_CALLS = {
    "add": "add", "sub": "sub", "mul": "mul", "div": "div", "matmul": "mul", "neg": "negate",
    "abs": "abs", "sign": "sign", "floor": "floor", "ceil": "ceil", "fract": "fract", "min": "min", "max": "max",
    "clamp": "clamp", "saturate": "saturate", "mix": "mix", "step": "step", "smoothstep": "smoothstep",
    "sqrt": "sqrt", "inversesqrt": "inverseSqrt", "pow": "pow", "exp": "exp", "exp2": "exp2", "log": "log",
    "log2": "log2", "sin": "sin", "cos": "cos", "tan": "tan", "asin": "asin", "acos": "acos", "atan2": "atan",
    "length": "length", "distance": "distance", "dot": "dot", "cross": "cross", "normalize": "normalize",
    "reflect": "reflect", "refract": "refract", "transpose": "transpose", "lt": "lessThan", "le": "lessThanEqual",
    "gt": "greaterThan", "ge": "greaterThanEqual", "eq": "equal", "ne": "notEqual", "and": "and", "or": "or",
    "not": "not", "select": "select", "bit_and": "bitAnd", "bit_or": "bitOr", "bit_xor": "bitXor",
    "bit_not": "bitNot", "shl": "shiftLeft", "shr": "shiftRight", "float_bits_to_uint": "floatBitsToUint",
    "uint_bits_to_float": "uintBitsToFloat", "inverse": "inverse", **TSL_NAMES,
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
    "vertex_position": ("vertexPosition", "positionGeometry", ["positionGeometry"]),
    "vertex_normal": ("vertexNormal", "normalGeometry", ["normalGeometry"]),
    "vertex_uv": ("vertexUv", "threeUv()", ["uv as threeUv"]),
    "model_matrix": ("modelMatrix", "modelWorldMatrix", ["modelWorldMatrix"]),
}
TEXTURE_ROLE_DEFAULTS = {
    "scene_color": ("viewportSharedTexture()", ["viewportSharedTexture"]),
    "scene_depth": ("viewportDepthTexture()", ["viewportDepthTexture"]),
}


def camel_case(name: str) -> str:
    head, *rest = name.split("_")
    return head + "".join(part[:1].upper() + part[1:] for part in rest)


def uniform_keys(names: list[str]) -> dict[str, str]:
    """The key of each uniform in the factory's returned ``uniforms`` (and in the ``.d.ts``).

    camelCase, as JavaScript APIs spell keys (the Python side keeps the graph's own names); where
    two uniforms would share a key (``fog_color`` and ``fogColor``), each of them keeps its graph
    name, which are distinct, and which no camelCase key of another uniform can equal (a name with
    an underscore is never a camelCase key; one without is its own camelCase form)."""
    camel = {name: camel_case(name) for name in names}
    shared = Counter(camel.values())
    return {name: key if shared[key] == 1 else name for name, key in camel.items()}


def factory_name(graph_name: str) -> str:
    words = re.sub(r"[^A-Za-z0-9]+", "_", graph_name).strip("_").split("_")
    return "create" + "".join(w[:1].upper() + w[1:] for w in words if w)[:64]


def _temp_names(program: Program) -> set[str]:
    """Every temporary, parameter and loop variable the naming pass gave out (TSL locals avoid them)."""
    names: set[str] = set()

    def visit(stmts: list[Stmt]) -> None:
        for stmt in stmts:
            if isinstance(stmt, Let):
                names.add(stmt.temp.name)
            else:
                names.update(state.name for state in stmt.states)
                names.add(stmt.index.name)
                visit(stmt.body)

    visit(program.body)
    for function in program.functions:
        names.update(p.name for p in function.params)
        visit(function.body)
    if program.vertex is not None:  # a material's vertex stage and varyings are factory locals too
        visit(program.vertex.body)
        names.update(v.name for v in program.vertex.varyings)
    return names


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
        self._locals: dict[tuple[str, str], str] | None = None

    @classmethod
    def implemented_ops(cls) -> set[str]:
        return set(FREE_CALLS) | {
            "const", "uniform", "texture", "builtin", "param", "loop_index", "loop_state", "loop", "loop_out",
            "call", "swizzle", "splat", "construct", "matrix", "to_float", "to_int", "to_uint", "mod", "sample",
            "sample_level", "load", "texture_size", "view_from_depth", "varying",
        }

    def use(self, *names: str) -> None:
        self.imports.update(names)

    def locals(self) -> dict[tuple[str, str], str]:
        """The factory's JavaScript variables for each texture and uniform input, from a namer.

        The API keys stay the inputs' own names (``uniforms.<name>``, the factory's ``<camelName>``
        parameter); the variables that hold them come from a namer that knows every generated
        name (imports, helpers, builtin parameters), every function and every temporary, so a
        uniform called ``projection`` or a texture called ``inverse_sqrt`` shadows nothing.
        """
        if self._locals is None:
            taken = {f.name for f in self.program.functions} | _temp_names(self.program)
            taken |= {BUILTIN_DEFAULTS[b][0] for b in BUILTIN_DEFAULTS} | {factory_name(self.program.name)}
            namer = Namer(taken)
            keys = {BUILTIN_DEFAULTS[b][0]: f"builtin {b}" for b in self.program.builtins}
            for t in self.program.textures:  # the factory's parameter keys are API: never renamed, never shared
                key = camel_case(t.name)
                if key in keys:
                    raise TargetError(f"texture '{t.name}' and {keys[key]} would both be the TSL factory "
                                      f"parameter '{key}'", op="texture", label=t.name,
                                      expected="texture names whose camelCase forms differ from each other and "
                                      "from the builtins' parameters", found=key)
                keys[key] = f"texture '{t.name}'"
            table = {("texture", t.name): namer.claim(camel_case(t.name)) for t in self.program.textures}
            table.update({("uniform", u.name): namer.claim(u.name) for u in self.program.uniforms})
            self._locals = table
        return self._locals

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
            parts = [int_literal_text(v, "tsl") for v in values]
        elif type_.scalar == "uint":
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
            return self.locals()[("uniform", e.attrs[0])]
        if op == "builtin":
            return BUILTIN_DEFAULTS[e.attrs[0]][0]
        if op == "texture":
            return self.locals()[("texture", e.attrs[0])]
        if op == "varying":  # a material's: the const holding three's varying( ... ) node
            assert self.program.vertex is not None
            return self.program.vertex.varyings[e.attrs[0]].name
        if op in ARITHMETIC:
            left, right = e.args
            args = [self.expr(operand) for operand in arithmetic_operands(left, right)]
        else:
            args = [self.expr(a) for a in e.args]
        if op in ("shl", "shr") and e.args[1].type.scalar == "int":  # WGSL shifts by a u32: say so in TSL too
            args[1] = f"{self.type_ctor(vector_of('uint', e.args[1].type.size))}( {args[1]} )"
        if op == "call":
            extra = [BUILTIN_DEFAULTS[b][0] for b in self.function_builtins.get(e.attrs[0].name, ())]
            return f"{e.attrs[0].name}( {', '.join(args + extra)} )"
        if op == "swizzle":
            letters = "".join("xyzw"[i] for i in e.attrs[0])
            return f"{args[0]}.{letters}"
        if op in ("splat", "construct", "matrix", "to_float", "to_int", "to_uint"):
            return f"{self.type_ctor(e.type)}( {', '.join(args)} )"
        if op == "mod":
            # A helper, not the expansion spelled out: ``x`` is needed twice, and printing it twice
            # would duplicate its text (and nested mods would grow exponentially).
            self.helpers["mod"] = MOD_HELPER
            self.use("sub", "mul", "floor", "div")
            return f"wgMod( {args[0]}, {args[1]} )"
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
        self.use("vec2", "add", "mul")
        sampled = f"{args[0]}.sample( wgTextureUv( {args[1]} ) )"
        if e.op == "sample_level":
            return f"{sampled}.level( {args[2]} )"
        return sampled

    # --- statements --------------------------------------------------------------------------------

    def block(self, stmts: list[Stmt], indent: str) -> list[str]:
        lines: list[str] = []
        for stmt in stmts:
            comment, self.inlined_from = inlined_comment(stmt.loc, getattr(self, "inlined_from", None))
            if comment:
                lines.append(f"{indent}// {comment}")
            if isinstance(stmt, Let) and stmt.value.op in TEXTURE_READS:
                # three.js stores every texture read in a variable of its own already: a named Const
                # would only add a copy of it, so the node is held in a plain JS constant.
                lines.append(f"{indent}const {stmt.temp.name} = {self.expr(stmt.value)};")
            elif isinstance(stmt, Let):
                self.use("Const")
                lines.append(f"{indent}const {stmt.temp.name} = Const( {self.expr(stmt.value)}, "
                             f"{js_string(stmt.temp.name)} );")
            else:
                lines.extend(self.loop(stmt, indent))
        return lines

    def loop(self, stmt: LoopStmt, indent: str) -> list[str]:
        self.use("Var", "Loop", "int")
        where = f"at {stmt.loc}" if stmt.loc else ""
        lines = [f"{indent}// loop '{comment_text(stmt.label or 'loop')}' {comment_text(where)}: at most "
                 f"{stmt.count} iterations"]
        for state, init in zip(stmt.states, stmt.inits, strict=True):
            lines.append(f"{indent}const {state.name} = Var( {self.expr(init)}, {js_string(state.name)} );")
        index = stmt.index.name
        lines.append(f"{indent}Loop( {{ start: int( 0 ), end: int( {stmt.count} ), type: 'int', condition: '<', "
                     f"name: {js_string(index)} }}, ( {{ {index} }} ) => {{")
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
        inputs = ", ".join(f"{{ name: {js_string(name)}, type: {js_string(TYPE_NAMES[type_.name])} }}"
                           for name, type_ in params)
        layout = (f"{{ name: {js_string(function.name)}, type: {js_string(TYPE_NAMES[function.return_type.name])}, "
                  f"inputs: [ {inputs} ] }}")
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
        return _environment.get_template("tsl.js.j2").render(
            functions=functions, main_body=main_body, result=result, **self.factory_parts("graph", program.builtins))

    def factory_parts(self, kind: str, builtins: list[str]) -> dict[str, Any]:
        """What every TSL module's factory is made of, for a graph and a material alike: its parameters
        (texture nodes, then the builtins it reads), its uniforms (camelCase keys, named in three.js),
        the textures it requires, the header and the revision check. Call it after the bodies are
        printed: it reads the imports they used."""
        program = self.program
        params = []
        for texture in program.textures:
            role = None if texture.required else _texture_role(texture.name, texture.kind)
            default = "null"
            if role is not None:
                default, needed = TEXTURE_ROLE_DEFAULTS[role]
                self.use(*needed)
            params.append({"key": camel_case(texture.name), "name": self.locals()[("texture", texture.name)],
                           "default": default,
                           "comment": comment_text(f"{texture.kind} texture node" +
                                                   (f": {texture.doc}" if texture.doc else ""))})
        for builtin in builtins:
            name, default, needed = BUILTIN_DEFAULTS[builtin]
            self.use(*needed)
            params.append({"key": name, "name": name, "default": default,
                           "comment": comment_text(f"builtin {builtin}")})
        uniforms = []
        keys = uniform_keys([u.name for u in program.uniforms])
        for u in program.uniforms:
            self.use("uniform")
            stored = uniform_storage(u.type)
            value = self.literal(stored, u.default)
            name = self.locals()[("uniform", u.name)]
            read = f"uniforms.{keys[u.name]}"
            if stored != u.type:  # a mat2 kept as a vec4 of its columns, rebuilt where it is read
                read = f"{self.call('mat2', [read + '.xy', read + '.zw'])}"
            doc = comment_text("; ".join(x for x in (u.doc, f"range {u.range[0]:g}..{u.range[1]:g}"
                                                      if u.range else "") if x))
            uniforms.append({"key": keys[u.name], "name": name, "read": read,
                             "three_name": js_string(THREE_UNIFORM_PREFIX + u.name), "value": value, "comment": doc})
        factory = factory_name(program.name)
        required = [{"name": self.locals()[("texture", t.name)],
                     "message": js_string(f"{factory}: the texture node `{camel_case(t.name)}` is required"),
                     "strict": False}
                    for t in program.textures if _texture_role(t.name, t.kind) is None and not t.required]
        required += [{"name": self.locals()[("texture", t.name)], "key": camel_case(t.name), "strict": True,
                      "message": js_string(f"{factory}: {kind} '{program.name}' requires the texture `"
                                           f"{camel_case(t.name)}`" + (f" ({t.doc})" if t.doc else "") +
                                           f": pass {camel_case(t.name)}: texture( yourTexture ) (three/tsl), "
                                           "a texture node holding a THREE.Texture; found ")}
                     for t in program.textures if t.required]
        if any(t.required for t in program.textures):
            self.helpers["required_texture"] = REQUIRED_TEXTURE_HELPER
        repeat = [self.locals()[("texture", t.name)] for t in program.textures if t.wrap == "repeat"]
        self.three_imports.add("REVISION")
        if repeat:
            self.three_imports.add("RepeatWrapping")
        header = [comment_text(line) for line in (
            f"watergraph {__version__}: {kind} '{program.name}'" + (f" from {program.loc}" if program.loc else ""),
            f"target: three.js TSL, three {THREE_VERSION} (r{THREE_VERSION.split('.')[1]}). Generated code: "
            "edit the Python graph, not this file.",
            *([program.doc.strip().splitlines()[0]] if program.doc else []),
        )]
        return {
            "header": header,
            "imports": sorted(self.imports),
            "three_imports": sorted(self.three_imports),
            "three_version": js_string(THREE_VERSION),
            "three_revision": js_string(THREE_REVISION),
            "revision_warning": js_string(f"{factory}: generated for three r{THREE_REVISION} ({THREE_VERSION}), "
                                          "running r"),
            "factory": factory,
            "graph_name": comment_text(program.name),
            "params": params,
            "required": required,
            "repeat": repeat,
            "uniforms": uniforms,
            "helpers": [self.helpers[k] for k in sorted(self.helpers)],
        }


def uniform_storage(type_: Type) -> Type:
    """The type a uniform of ``type_`` has in three.js: its own, but a mat2 is a vec4 of its two columns
    (x, y = column 0; z, w = column 1). three r187 declares a ``mat2`` uniform but never uploads it
    (its ``UniformsGroup`` has no Matrix2 update, so the shader reads zeros)."""
    return VEC4 if type_ == MAT2 else type_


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


REQUIRED_TEXTURE_HELPER = """// A required texture input (wg.texture(..., required=True)) has no stand-in: anything but
// a texture node holding a texture is refused, and the error says what was given (never its value).
const wgHoldsTexture = ( node ) =>
	node != null && node.isTextureNode === true && node.value != null && node.value.isTexture === true;
const wgGivenInstead = ( node ) => node == null ? 'nothing'
	: node.isTexture === true ? 'a THREE.Texture, not a node: wrap it in texture( ... )'
	: node.isTextureNode === true ? 'a texture node without a texture'
	: typeof node === 'string' ? 'a string (a file name? load the texture first)' : typeof node;"""
MOD_HELPER = """// GLSL mod (floored): TSL's mod follows the backend's %, which truncates on WebGPU. A JS helper
// takes x once, so its node is shared (three.js gives a node used twice one temporary).
const wgMod = ( x, y ) => sub( x, mul( y, floor( div( x, y ) ) ) );"""
UV_HELPER = """// screen-oriented uv (origin bottom-left) to three.js texture coordinates (origin top-left):
// (u, 1 - v), exactly, written so that uv is read once (three.js gives a node read twice a temporary).
const wgTextureUv = ( uv ) => add( mul( uv, vec2( 1.0, - 1.0 ) ), vec2( 0.0, 1.0 ) );"""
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
