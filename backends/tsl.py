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
calls (``mix(a, b, t)``); only ``.toConst(name)`` / ``.toVar(name)`` (named temporaries and loop
state), ``.assign``, ``.sample``/``.load`` (texture nodes), ``.element`` (a ``uniformArray``, the only
way to read it padded) and swizzles are member accesses.

Types: the module passes ``tsc --strict --checkJs`` against ``@types/three`` (tests/test_checkjs.py).
Its JSDoc imports ``Options`` and ``Result`` from the ``.tsl.d.ts`` beside it (so the check also
proves the module implements its declarations), types each helper and each ``Fn``'s parameters
from the graph's types (:func:`.tsl_helpers.node_type`), and uses what the typings accept: ``x.toConst(name)``
(typed by its node; ``Const(x, name)`` is not), one floored-mod helper per operand types. Where
@types/three 0.187 lacks a declaration, one commented helper states it: ``wgTextureSize`` (the
uvec2 of ``textureSize``), the integer ``min``/``max``/``clamp`` aliases, ``wgLoop`` (``Loop``'s
``name`` option).
"""

from __future__ import annotations

import re
from typing import Any, ClassVar

from watergraph.builtins import BUILTINS
from watergraph.errors import TargetError
from watergraph.naming import Namer, comment_text, file_stem, js_string
from watergraph.ops import OPS
from watergraph.program import Expr, FunctionDef, Let, LoopStmt, Program, Stmt, Temp
from watergraph.types import Type, vector_of
from watergraph.version import __version__

from .clike import (
    ARITHMETIC,
    VERTEX_ATTRIBUTES,
    arithmetic_operands,
    format_float,
    int_literal_text,
    literals_only,
)
from .printer import StatementPrinter
from .templating import render
from .texture_rows import row_flipped
from .tsl_helpers import (
    DEPTH_HELPER,
    ELEMENT_COMMENT,
    FREE_CALLS,
    INT_IVEC2,
    INTEGER_COMMENT,
    INTEGER_UNTYPED,
    LOAD_HELPER,
    LOOP_HELPER,
    MOD_COMMENT,
    REQUIRED_TEXTURE_HELPER,
    ROWS_COMMENT,
    SIZE_HELPER,
    STRICT_UNIFORMS_HELPER,
    TYPE_NAMES,
    UV_HELPER,
    VIEW_FROM_DEPTH_HELPER,
    camel_case,
    converted_constant,
    factory_name,
    mod_helper,
    node_type,
    reading_uniform_arrays,
    uniform_keys,
    uniform_storage,
)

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
    "texture_row0": "top: a colour read's flip (u, 1 - v) is folded into its uv where exact (texture_rows)",
    "mod": "wgMod(x, y) = x - y * floor(x / y); TSL mod follows the backend's %",
    "atan2": "atan(y, x)",
    "select": "select(cond, a, b)",
    "constant_conversion": "a conversion of a constant is printed as the converted literal (three: uint(-5) is 0u)",
    "constant_integers": "an integer op of literals only is printed as its wrapped value (WGSL refuses an overflow); "
                         "a temporary of literals only is a Var, not a Const, which three's WGSL would fold onward",
}
BUILTIN_DEFAULTS = {
    "screen_uv": ("screenUv", "vec2( screenUV.x, oneMinus( screenUV.y ) )", ["vec2", "screenUV", "oneMinus"]),
    "frag_coord": ("fragCoord", "vec2( screenCoordinate.x, sub( screenSize.y, screenCoordinate.y ) )",
                   ["vec2", "screenCoordinate", "screenSize", "sub"]),
    "resolution": ("resolution", "screenSize", ["screenSize"]),
    "time": ("time", "threeTime", ["time as threeTime"]),
    "view_position": ("viewPosition", "positionView", ["positionView"]),
    "view_normal": ("viewNormal", "normalView", ["normalView"]),
    "world_position": ("worldPosition", "positionWorld", ["positionWorld"]),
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

    for function in program.functions:
        names.update(p.name for p in function.params)
        visit(function.body)
    for stage in program.stages:  # a material's vertex stage and varyings are factory locals too
        visit(stage.body)
        names.update(v.name for v in stage.varyings)
    return names


class TslEmitter(StatementPrinter):
    target: ClassVar[str] = "tsl"
    file_suffix: ClassVar[str] = ".tsl.js"
    conventions: ClassVar[dict[str, str]] = CONVENTIONS
    indent_unit: ClassVar[str] = "\t"

    def __init__(self, program: Program, module_stem: str | None = None) -> None:
        self.program = program
        self.module_stem = module_stem or file_stem(program.name)
        self.imports: set[str] = set()
        self.three_imports: set[str] = set()
        self.helpers: dict[str, str] = {}
        self.function_builtins = entry_point_builtins_by_function(program)
        self.inlined_functions = reading_uniform_arrays(program)  # no layout: see reading_uniform_arrays
        self.unnamed = False  # emitting the body of one of those (see declared)
        self._locals: dict[tuple[str, str], str] | None = None

    @classmethod
    def implemented_ops(cls) -> set[str]:
        return set(FREE_CALLS) | {
            "const", "uniform", "texture", "builtin", "param", "loop_index", "loop_state", "loop", "loop_out",
            "call", "swizzle", "splat", "construct", "matrix", "to_float", "to_int", "to_uint", "mod", "sample",
            "sample_level", "load", "texture_size", "view_from_depth", "varying", "index",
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

    def array_literal(self, type_: Type, values: tuple[Any, ...]) -> str:
        """A ``uniformArray``'s initial elements: numbers for float elements, else three.js vectors
        (``node.array[k]`` is what a user updates), and the element type."""
        element = type_.element
        assert element is not None
        if element.size == 1:
            items = [format_float(v) for v in values]
        else:
            vector = f"Vector{element.size}"
            self.three_imports.add(vector)
            items = [f"new {vector}( {', '.join(format_float(v) for v in values[k:k + element.size])} )"
                     for k in range(0, len(values), element.size)]
        if len(set(items)) == 1:  # one value repeated (a zero default): say it once
            return f"Array.from( {{ length: {type_.size} }}, () => {items[0]} ), {js_string(element.name)}"
        return f"[ {', '.join(items)} ], {js_string(element.name)}"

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
        folded = converted_constant(e)  # see CONVENTIONS: constant_conversion, constant_integers
        if folded is not None:
            return self.literal(e.type, folded)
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
        if op == "index":  # the element read clamped, as every target does (uniformArray pads to vec4)
            last = e.args[0].type.size - 1
            index_type = e.args[1].type
            if e.args[1].op == "const":
                position = self.literal(index_type, (min(max(int(e.args[1].attrs[0][0]), 0), last),))
            else:
                clamp = self.integer_call("clamp", index_type, index_type, index_type, index_type)
                position = (f"{clamp}( {args[1]}, {self.literal(index_type, (0,))}, "
                            f"{self.literal(index_type, (last,))} )")
            return f"{self.element_helper(e.type)}( {args[0]}, {position} )"
        if op == "swizzle":
            letters = "".join("xyzw"[i] for i in e.attrs[0])
            return f"{args[0]}.{letters}"
        if op in ("splat", "construct", "matrix", "to_float", "to_int", "to_uint"):
            return f"{self.type_ctor(e.type)}( {', '.join(args)} )"
        if op == "mod":
            # A helper, not the expansion spelled out: ``x`` is needed twice, and printing it twice
            # would duplicate its text (and nested mods would grow exponentially).
            name, text = mod_helper(e.args[0].type, e.args[1].type)
            self.helpers.setdefault("mod", MOD_COMMENT)
            self.helpers[f"mod {name}"] = text
            self.use("sub", "mul", "floor", "div")
            return f"{name}( {args[0]}, {args[1]} )"
        if op in ("sample", "sample_level"):
            return self.print_sample(e, args)
        if op == "load":
            self.helpers["load"] = LOAD_HELPER
            self.helpers["size"] = SIZE_HELPER
            self.integer_call("clamp", INT_IVEC2, INT_IVEC2, INT_IVEC2, INT_IVEC2)
            self.use("ivec2", "textureSize", "sub")
            value = f"wgTexelAt( {args[0]}, {args[1]} )"
            return f"{value}.x" if e.args[0].type.name == "depth2d" else value
        if op == "texture_size":
            self.helpers["size"] = SIZE_HELPER
            self.use("textureSize")
            return self.call("vec2", [f"wgTextureSize( {args[0]} )"])
        if op == "view_from_depth":
            self.helpers["view_from_depth"] = VIEW_FROM_DEPTH_HELPER
            self.use("Fn", "vec4", "sub", "mul", "div")
            self.three_imports.add("WebGPUCoordinateSystem")
            return f"wgViewFromDepth( {args[0]}, {args[1]}, {args[2]} )"
        free = FREE_CALLS.get(op)
        if op in INTEGER_UNTYPED and e.type.scalar in ("int", "uint"):
            return f"{self.integer_call(op, e.type, *(a.type for a in e.args))}( {', '.join(args)} )"
        if free is None:
            raise TargetError(f"op '{op}' cannot be expressed in tsl", op=op, label=e.label, location=e.loc,
                              expected="an op the TSL emitter implements", found=OPS[op].doc if op in OPS else op)
        return self.call(free, args)

    def element_helper(self, element: Type) -> str:
        """The typed read of a ``uniformArray`` element (see :data:`.tsl_helpers.ELEMENT_COMMENT`)."""
        type_name = TYPE_NAMES[element.name]
        name = f"wgElement{type_name[:1].upper()}{type_name[1:]}"
        self.helpers.setdefault("element", ELEMENT_COMMENT)
        self.helpers[f"element {name}"] = (
            f"/** @type {{( array: UniformArrayNode<'{type_name}'>, index: Node<'int'> ) => {node_type(element)}}} */\n"
            f"const {name} = ( array, index ) => /** @type {{{node_type(element)}}} */ "
            f"( /** @type {{unknown}} */ ( array.element( index ) ) );")
        return name

    def integer_call(self, op: str, result: Type, *operands: Type) -> str:
        """The typed alias of ``min``/``max``/``clamp`` over integer operands (see :data:`INTEGER_COMMENT`)."""
        words = [TYPE_NAMES[t.name][:1].upper() + TYPE_NAMES[t.name][1:] for t in dict.fromkeys(operands)]
        name = f"wg{op[:1].upper()}{op[1:]}{''.join(words)}"
        params = ", ".join(f"{'abc'[i]}: {node_type(t)}" for i, t in enumerate(operands))
        self.helpers.setdefault("integer", INTEGER_COMMENT)
        self.helpers[f"integer {name}"] = (f"const {name} = /** @type {{( {params} ) => {node_type(result)}}} */ "
                                           f"( /** @type {{unknown}} */ ( {op} ) );")
        self.use(op)
        return name

    def print_sample(self, e: Expr, args: list[str]) -> str:
        if e.args[0].type.name == "depth2d":
            self.helpers["depth"] = DEPTH_HELPER
            self.helpers["size"] = SIZE_HELPER
            self.integer_call("clamp", INT_IVEC2, INT_IVEC2, INT_IVEC2, INT_IVEC2)
            self.use("ivec2", "vec2", "floor", "textureSize", "sub", "mul")
            return f"wgDepthAt( {args[0]}, {args[1]} )"
        flipped = row_flipped(e.args[1], e.args[0].attrs[2])  # see CONVENTIONS: texture_row0
        if flipped is None:
            self.helpers["uv"] = UV_HELPER
            self.use("vec2", "add", "mul")
        else:
            self.helpers["rows"] = ROWS_COMMENT
        sampled = f"{args[0]}.sample( {f'wgTextureUv( {args[1]} )' if flipped is None else self.expr(flipped)} )"
        return f"{sampled}.level( {args[2]} )" if e.op == "sample_level" else sampled

    # --- statements --------------------------------------------------------------------------------

    def let_line(self, stmt: Let) -> str:
        if stmt.value.op in TEXTURE_READS:
            # three.js stores every texture read in a variable of its own already: a named Const
            # would only add a copy of it, so the node is held in a plain JS constant.
            return f"const {stmt.temp.name} = {self.expr(stmt.value)};"
        held = "toVar" if literals_only(stmt.value) else "toConst"  # a Var of literals only: CONVENTIONS
        return f"const {stmt.temp.name} = {self.expr(stmt.value)}.{held}({self.declared(stmt.temp)});"

    def state_declaration(self, state: Temp, init: Expr) -> str:
        return f"const {state.name} = {self.expr(init)}.toVar({self.declared(state)});"

    def loop_open(self, stmt: LoopStmt) -> str:
        self.use("Loop", "int")
        self.helpers["loop"] = LOOP_HELPER
        index = stmt.index.name
        return f"wgLoop( {stmt.count}, {js_string(index)}, ( {{ {index} }} ) => {{"

    def state_update(self, state: Temp, update: Expr) -> str:
        return f"{state.name}.assign( {self.expr(update)} );"

    def loop_exit(self, stop: Expr) -> list[tuple[int, str]]:
        self.use("If", "Break")
        return [(0, f"If( {self.expr(stop)}, () => {{"), (1, "Break();"), (0, "} );")]

    def loop_close(self) -> str:
        return "} );"

    def declared(self, temp: Temp) -> str:
        """No name in a function three inlines: its locals land in the caller's scope once per call, and
        three renamed the clash, export_ to export__1 (which GLSL ES refuses)."""
        return "" if self.unnamed else f" {js_string(temp.name)} "

    def function_block(self, function: FunctionDef) -> dict[str, Any]:
        self.use("Fn")
        self.unnamed = function.name in self.inlined_functions
        body = self.block(function.body, 3)
        self.unnamed = False
        result = self.expr(function.result)
        extra = [(BUILTIN_DEFAULTS[b][0], BUILTINS[b]) for b in self.function_builtins.get(function.name, ())]
        params = [(p.name, p.type) for p in function.params] + extra
        inputs = ", ".join(f"{{ name: {js_string(name)}, type: {js_string(TYPE_NAMES[type_.name])} }}"
                           for name, type_ in params)
        layout = (f"{{ name: {js_string(function.name)}, type: {js_string(TYPE_NAMES[function.return_type.name])}, "
                  f"inputs: [ {inputs} ] }}") if function.name not in self.inlined_functions else None
        return {
            "comment": self.function_comment(function),
            "name": function.name,
            "params": ", ".join(name for name, _ in params),
            "param_types": ", ".join(node_type(type_) for _, type_ in params),
            "body": body,
            "result": result,
            "layout": layout,
        }

    def emit(self) -> str:
        program = self.program
        self.use("Fn")
        functions = [self.function_block(f) for f in program.functions]
        main_body = self.block(program.fragment.body, 2)
        result = self.expr(program.fragment.result)
        return render(
            "tsl.js.j2",
            functions=functions, main_body=main_body, result=result,
            **self.factory_parts("graph", program.builtins, functions))

    def factory_parts(self, kind: str, builtins: list[str], functions: list[dict[str, Any]]) -> dict[str, Any]:
        """What every TSL module's factory is made of, for a graph and a material alike: its parameters
        (texture nodes, then the builtins it reads), its uniforms (camelCase keys, named in three.js),
        the textures it requires, the header and the revision check. Call it after the bodies are
        printed: it reads the imports they used."""
        program = self.program
        params = []
        for texture in program.textures:
            role = None if texture.required else _texture_role(texture.name, texture.kind)
            default = None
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
            call = "uniformArray" if u.type.kind == "array" else "uniform"
            self.use(call)
            stored = uniform_storage(u.type)
            value = self.array_literal(u.type, u.default) if u.type.kind == "array" else self.literal(stored, u.default)
            name = self.locals()[("uniform", u.name)]
            read = f"uniforms.{keys[u.name]}"
            if stored != u.type:  # a mat2 kept as a vec4 of its columns, rebuilt where it is read
                read = f"{self.call('mat2', [read + '.xy', read + '.zw'])}"
            doc = comment_text("; ".join(x for x in (u.doc, f"range {u.range[0]:g}..{u.range[1]:g}"
                                                      if u.range else "") if x))
            # @types/three declares uniformArray's node as UniformArrayNode<string>: the cast names its element
            element = u.type.element if u.type.kind == "array" else None
            cast = f"UniformArrayNode<'{TYPE_NAMES[element.name]}'>" if element is not None else ""
            uniforms.append({"key": keys[u.name], "name": name, "read": read, "call": call,
                             "open": f"/** @type {{{cast}}} */ ( " if cast else "", "close": " )" if cast else "",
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
        self.helpers["strict_uniforms"] = STRICT_UNIFORMS_HELPER  # the returned uniforms refuse unknown keys
        helpers = self.helper_texts()
        typed = "\n".join([*helpers, *(f["param_types"] for f in functions)])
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
            "factory_quoted": js_string(factory),
            "graph_name": comment_text(program.name),
            "params": params,
            "required": required,
            "repeat": repeat,
            "uniforms": uniforms,
            "helpers": helpers,
            "type_imports": [name for name in ("Node", "NodeBuilder", "TextureNode", "UniformArrayNode")
                             if re.search(rf"\b{name}\b", typed)],
            "types_module": js_string(f"./{self.module_stem}.tsl.js"),
            "options_type": "{Partial<Options>}" if required else "{Options}",
        }


    def helper_texts(self) -> list[str]:
        """The module's helpers in a stable order; each group (``mod``, ``integer``) under its one comment."""
        groups: dict[str, list[str]] = {}
        for key in sorted(self.helpers):
            groups.setdefault(key.split(" ")[0], []).append(self.helpers[key])
        return ["\n".join(texts) for _, texts in sorted(groups.items())]


ENTRY_POINT_BUILTINS = ("screen_uv", "frag_coord", "view_position", "view_normal", "world_position",
                        *VERTEX_ATTRIBUTES)


def entry_point_builtins_by_function(program: Program) -> dict[str, list[str]]:
    """Entry-point builtins each function reads, itself or through the functions it calls.

    three.js turns a ``Fn`` with a layout into a real shader function, and its WGSL declares a
    fragment builtin or varying (``screenUV``, ``positionView``) and a vertex attribute
    (``positionGeometry``) as parameters of the entry point only: read inside such a function, the
    former silently becomes zero and the latter leaves the vertex shader uncompiled (nothing is
    drawn). So these builtins are passed in as extra trailing parameters, named like the factory's
    own parameters (which they shadow).
    """
    return {function.name: sorted(function.reads.builtins.intersection(ENTRY_POINT_BUILTINS))
            for function in program.functions}


def _texture_role(name: str, kind: str) -> str | None:
    """Which three.js built-in feeds a texture input by default: by name, scene_color / scene_depth."""
    if name == "scene_color" and kind == "color":
        return "scene_color"
    if name == "scene_depth" and kind == "depth":
        return "scene_depth"
    return None


def emit_tsl(program: Program, module_stem: str | None = None) -> str:
    """The module's text; ``module_stem`` is its file name without ``.tsl.js`` (default: from the graph's
    name), which its JSDoc names to import its types from the ``.tsl.d.ts`` beside it."""
    return TslEmitter(program, module_stem).emit()
