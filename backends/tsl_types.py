"""TypeScript declarations (``.tsl.d.ts``) for an emitted TSL module, written from the graph's types.

A TypeScript app that imports ``./water.tsl.js`` gets the declarations beside it: the factory's
options as ``@types/three`` node types (a texture input is a ``TextureNode``, so ``reflector()`` or
``texture(map)`` fit; a builtin is a ``Node`` of its exact type), each uniform as
``UniformNode<type, value>`` (``.value`` is a ``number``, ``Vector3``, ``Matrix4``, ...), and the
exact ``colorNode`` type. Texture inputs without a three.js default are required properties, so a
missing one is a compile error, not only the factory's run-time error. The interfaces are
``Options``, ``Uniforms`` and ``Result`` in every module; a material's ``Result`` adds its
``positionNode`` (and ``normalNode``), and its options are the builtins its factory takes
(:meth:`.TslMaterialEmitter.factory_builtins`). The module's own JSDoc imports ``Options`` and
``Result`` from here, so ``tsc --checkJs`` holds the module to these declarations.
"""

from __future__ import annotations

from watergraph.builtins import BUILTINS
from watergraph.naming import comment_text
from watergraph.program import Program
from watergraph.version import __version__

from .tsl import (
    BUILTIN_DEFAULTS,
    THREE_VERSION,
    _texture_role,
    camel_case,
    factory_name,
    uniform_keys,
    uniform_storage,
)
from .tsl_stages import TslMaterialEmitter

# The value a UniformNode of each watergraph type holds in three.js (UniformNode.d.ts: UniformValue).
UNIFORM_VALUES = {"float": "number", "int": "number", "uint": "number", "bool": "boolean", "vec2": "Vector2",
                  "vec3": "Vector3", "vec4": "Vector4", "ivec2": "Vector2", "ivec3": "Vector3", "ivec4": "Vector4",
                  "uvec2": "Vector2", "uvec3": "Vector3", "uvec4": "Vector4", "mat3": "Matrix3", "mat4": "Matrix4"}
VALUE_IMPORTS = ("Matrix3", "Matrix4", "Vector2", "Vector3", "Vector4")


def _doc(text: str, indent: str) -> list[str]:
    return [f"{indent}/** {comment_text(text)} */"] if text else []


def emit_tsl_types(program: Program) -> str:
    # The interfaces have fixed names (the module is their namespace: ``import type { Uniforms } from
    # './water.tsl.js'``): no identifier but the factory's is made from the graph's name.
    prefix = ""
    factory = factory_name(program.name)
    used = {"Node"}
    options: list[str] = []
    required = False
    for texture in program.textures:
        has_default = not texture.required and _texture_role(texture.name, texture.kind) is not None
        required = required or not has_default
        used.add("TextureNode")
        default = "" if not has_default else " Default: the renderer's viewport texture."
        if texture.required:
            default = " Required, no stand-in: a texture node holding a THREE.Texture."
        options += _doc(f"{texture.kind} texture node" + (f": {texture.doc}." if texture.doc else ".") + default,
                        "\t")
        options.append(f"\t{camel_case(texture.name)}{'' if not has_default else '?'}: TextureNode;")
    material = program.vertex is not None
    kind = "material" if material else "graph"
    builtins = TslMaterialEmitter(program).factory_builtins() if material else program.builtins
    for builtin in builtins:
        name, default, imports = BUILTIN_DEFAULTS[builtin]
        for spelled in imports:  # name the three.js node, not the module's import alias
            if " as " in spelled:
                original, alias = spelled.split(" as ")
                default = default.replace(alias, original)
        options += _doc(f"builtin {builtin}; default: {default}", "\t")
        options.append(f"\t{name}?: Node<'{BUILTINS[builtin].name}'>;")
    uniforms: list[str] = []
    keys = uniform_keys([u.name for u in program.uniforms])
    for u in program.uniforms:
        doc = "; ".join(x for x in (u.doc, f"range {u.range[0]:g}..{u.range[1]:g}" if u.range else "") if x)
        if u.type.kind == "array":  # a uniformArray: update its elements in `.array` (numbers or vectors)
            used.add("UniformArrayNode")
            uniforms += _doc(f"{doc}{'; ' if doc else ''}{u.type}: set the elements of `.array`", "\t")
            assert u.type.element is not None
            uniforms.append(f"\t{keys[u.name]}: UniformArrayNode<'{u.type.element.name}'>;")
            continue
        stored = uniform_storage(u.type)  # a mat2 is a vec4 of its columns (see uniform_storage)
        value = UNIFORM_VALUES[stored.name]
        if value != "number" and value != "boolean":
            used.add(value)
        used.add("UniformNode")
        uniforms += _doc(doc, "\t")
        uniforms.append(f"\t{keys[u.name]}: UniformNode<'{stored.name}', {value}>;")
    result_type = program.fragment.result.type.name
    stage_nodes = []
    if material:
        assert program.vertex is not None
        stage_nodes = ["\t/** The displaced vertex position in object space, for a NodeMaterial's positionNode. */",
                       "\tpositionNode: Node<'vec3'>;"]
        if program.vertex.normal is not None:
            stage_nodes += ["\t/** The normal in view space, for a NodeMaterial's normalNode. */",
                            "\tnormalNode: Node<'vec3'>;"]
    header = [comment_text(line) for line in (
        f"watergraph {__version__}: types of {kind} '{program.name}'" + (f" from {program.loc}" if program.loc else ""),
        f"three {THREE_VERSION}, @types/three {THREE_VERSION}. Generated: edit the Python graph, not this file.",
    )]
    lines = [f"// {line}" for line in header]
    lines += ["", f"import type {{ {', '.join(sorted(used))} }} from 'three/webgpu';", "",
              "/** The three.js release this module was generated for and tested against. */",
              f"export declare const THREE_VERSION: '{THREE_VERSION}';", "",
              f"/** The inputs of {factory}: each defaults to the matching three.js node unless marked required. */",
              f"export interface {prefix}Options {{", *options, "}", "",
              f"/** The uniforms of '{comment_text(program.name)}': set `.value` to drive them. */",
              f"export interface {prefix}Uniforms {{", *uniforms, "}", "",
              f"export interface {prefix}Result {{", *stage_nodes,
              f"\t/** The {kind}'s colour, for a NodeMaterial's colorNode. */",
              f"\tcolorNode: Node<'{result_type}'>;",
              f"\tuniforms: {prefix}Uniforms;",
              "}", ""]
    if program.doc:
        lines += _doc(program.doc.strip().splitlines()[0], "")
    lines.append(f"export declare function {factory}( options{'' if required else '?'}: {prefix}Options ): "
                 f"{prefix}Result;")
    return "\n".join(lines) + "\n"
