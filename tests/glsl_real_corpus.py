"""The real-code GLSL corpus (``tests/glsl_real/``): verbatim files from public, permissively
licensed shader libraries, and a probe for every function they define.

A probe is a small GLSL wrapper, ``vec4 wg_probe_N(vec2 uv)``, appended after the verbatim file: it
calls one corpus function with arguments built from the screen position and maps the result to a
colour. The same text is imported by watergraph and compiled as written by moderngl, so the corpus
files themselves are never edited. A function "imports verbatim" when its file imports and its
probe lowers to a graph.

Arguments stay in ranges where the functions are smooth and every GPU computes the same to well
under 1/255 (noise at a few cells per screen, easings on [0, 1]); ``ARGUMENTS`` overrides the
defaults per function where the default would be meaningless (a period, a shininess).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

REAL = Path(__file__).resolve().parent / "glsl_real"

# How three.js itself compiles its GLSL ES 1.00-style chunks as GLSL 3: the same two defines head the
# shader (its WebGL2 prefix); they are part of "the GLSL as written" for the moderngl ground truth.
THREE_PREFIX = "#define varying in\n#define texture2D texture\n"


@dataclass(frozen=True)
class RealFile:
    name: str
    prelude: tuple[str, ...] = ()  # corpus files the library itself puts before this one
    uniforms: dict[str, object] = field(default_factory=dict)  # uniform values for the probes (both sides)
    textures: tuple[str, ...] = ()  # sampler uniforms, bound to the fixture colour texture
    includes: dict[str, str] = field(default_factory=dict)  # `#include <name>` -> corpus file, as three.js does
    builtins: tuple[str, ...] = ()  # uniforms that are watergraph builtins (inputs=), by the builtin's name
    defines: dict[str, object] = field(default_factory=dict)  # the material's defines

    def import_options(self) -> dict[str, object]:
        """How a user imports it: the library's chunks as an include mapping, its defines, uniforms."""
        import watergraph as wg

        return {"uniforms": dict(self.uniforms), "defines": dict(self.defines),
                "inputs": {name: getattr(wg, name) for name in self.builtins},
                "includes": {name: (REAL / f"{file}.glsl").read_text() for name, file in self.includes.items()}}


FILES = [
    RealFile("beckmann_distribution"), RealFile("blend_color_dodge"), RealFile("blend_overlay"),
    RealFile("blend_soft_light"), RealFile("colormap_viridis"), RealFile("easing_back_in_out"),
    RealFile("easing_bounce_out"), RealFile("easing_circular_in_out"), RealFile("easing_elastic_in_out"),
    RealFile("easing_exponential_in_out"), RealFile("easing_quintic_in_out"), RealFile("easing_sine_in_out"),
    RealFile("hsl2rgb"), RealFile("map"), RealFile("noise_classic2d"), RealFile("noise_classic3d"),
    RealFile("noise_periodic2d"), RealFile("noise_periodic3d"), RealFile("noise_simplex2d"),
    RealFile("noise_simplex3d"), RealFile("noise_simplex4d"), RealFile("random"), RealFile("rotation_2d"),
    RealFile("rotation_3d"), RealFile("three_common"), RealFile("three_packing"),
    RealFile("three_colorspace"), RealFile("three_bsdfs", prelude=("three_common",)),
    RealFile("three_tonemapping", uniforms={"toneMappingExposure": 1.0}),
    RealFile("three_water", uniforms={"sunColor": (1.0, 0.9, 0.7), "sunDirection": (0.6, 0.7, 0.38)},
             textures=("normalSampler", "mirrorSampler"), builtins=("time",)),
    RealFile("three_bokeh", uniforms={"nearClip": 0.5, "farClip": 2.0}, textures=("tDepth", "tColor"),
             includes={"common": "three_common", "packing": "three_packing"},
             defines={"DEPTH_PACKING": 1, "PERSPECTIVE_CAMERA": 1}),
]

SCALAR_ARGS = ["uv.x", "uv.y", "0.5", "0.25", "0.75", "0.6", "0.4"]
DEFAULT_ARGS: dict[str, list[str]] = {
    "float": SCALAR_ARGS,
    "int": ["3", "2", "1"],
    "vec2": ["uv * 4.0", "vec2(3.0, 5.0)", "vec2(uv.y, 0.5)"],
    "vec3": ["vec3(uv, 0.5)", "vec3(uv.y, 0.3, uv.x)", "vec3(0.2, 0.8, 0.6)"],
    "vec4": ["vec4(uv, 0.5, 0.25)", "vec4(uv.y, 0.3, uv.x, 0.8)", "vec4(0.2, 0.8, 0.6, 0.4)"],
    "mat2": ["mat2(1.0 + uv.x, 0.3, -0.2, 1.0 + uv.y)"],
    "mat3": ["mat3(1.0 + uv.x, 0.1, 0.2, 0.3, 1.0 + uv.y, 0.1, 0.2, 0.3, 1.5)"],
    "mat4": ["mat4(1.0 + uv.x, 0.1, 0.0, 0.0, 0.2, 1.0 + uv.y, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.1, 0.2, -1.0, 1.0)"],
}
ARGUMENTS: dict[tuple[str, str], list[str]] = {
    # noise: a few cells across the screen; the 3D/4D variants slice at a fixed depth
    ("snoise", "vec3"): ["vec3(uv * 4.0, 0.5)"], ("snoise", "vec4"): ["vec4(uv * 4.0, 0.5, 0.25)"],
    ("cnoise", "vec3"): ["vec3(uv * 4.0, 0.5)"],
    ("pnoise", "vec3,vec3"): ["vec3(uv * 4.0, 0.5)", "vec3(3.0, 5.0, 7.0)"],
    ("beckmannDistribution", "float,float"): ["0.5 + 0.5 * uv.x", "0.2 + 0.6 * uv.y"],
    ("D_BlinnPhong", "float,float"): ["4.0 + 30.0 * uv.x", "uv.y"],
    ("BRDF_BlinnPhong", "vec3,vec3,vec3,vec3,float"): ["normalize(vec3(uv - 0.5, 1.0))", "vec3(0.0, 0.0, 1.0)",
                                                        "normalize(vec3(0.2, 0.3, 1.0))", "vec3(0.04)", "8.0"],
    ("sunLight", "vec3,vec3,float,float,float,vec3,vec3"): [
        "normalize(vec3(uv - 0.5, 1.0))", "normalize(vec3(0.1, 0.2, 1.0))", "20.0", "2.0", "0.5", "vec3(0.1)",
        "vec3(0.0)"],
    # pow(x, y) is undefined in GLSL for x < 0 (GPUs return NaN), which the second half of this
    # easing's domain hits as written: probe the half where it is defined.
    ("qinticInOut", "float"): ["uv.x * 0.5"],  # (sic: the library spells it so)
    ("getNoise", "vec2"): ["uv * 100.0"],
    ("getDepth", "vec2"): ["uv"],
    ("perspectiveDepthToViewZ", "float,float,float"): ["uv.x", "0.5", "10.0"],
    ("orthographicDepthToViewZ", "float,float,float"): ["uv.x", "0.5", "2.0"],
    ("viewZToOrthographicDepth", "float,float,float"): ["-0.5 - uv.x", "0.5", "2.0"],
    ("viewZToPerspectiveDepth", "float,float,float"): ["-0.5 - uv.x * 2.0", "0.5", "10.0"],
    ("transformDirection", "vec3,mat4"): ["vec3(uv, 0.5)", DEFAULT_ARGS["mat4"][0]],
}
SHOW = {
    "float": "vec4(vec3(r) * 0.5 + 0.5, 1.0)",
    "vec2": "vec4(r * 0.5 + 0.5, 0.5, 1.0)",
    "vec3": "vec4(r * 0.5 + 0.5, 1.0)",
    "vec4": "r * 0.5 + 0.5",
    "bool": "vec4(vec3(r ? 1.0 : 0.0), 1.0)",
    "mat2": "vec4(r * vec2(uv.x, 1.0), r * vec2(0.5, uv.y)) * 0.5 + 0.5",
    "mat3": "vec4(r * vec3(uv, 0.5) * 0.5 + 0.5, 1.0)",
    "mat4": "r * vec4(uv, 0.5, 1.0) * 0.5 + 0.5",
}

TYPE = r"(?:float|int|bool|void|[biu]?vec[234]|mat[234](?:x[234])?)"
DEFINITION = re.compile(rf"^[ \t]*(?:(?:highp|mediump|lowp)\s+)?({TYPE})\s+(\w+)\s*\(([^)]*)\)\s*\{{?[ \t]*(?://.*)?$",
                        re.M)
QUALIFIERS = {"const", "in", "out", "inout", "highp", "mediump", "lowp"}


@dataclass(frozen=True)
class Probe:
    file: RealFile
    index: int
    function: str
    parameters: tuple[tuple[str, str], ...]  # (qualifier, type)
    returns: str

    @property
    def name(self) -> str:
        return f"wg_probe_{self.index}"

    @property
    def label(self) -> str:
        return f"{self.file.name}:{self.function}({','.join(t for _, t in self.parameters)})"

    def glsl(self) -> str:
        key = (self.function, ",".join(t for _, t in self.parameters))
        chosen = ARGUMENTS.get(key)
        counters: dict[str, int] = {}
        args, setup, shown = [], [], None
        for position, (qualifier, type_name) in enumerate(self.parameters):
            k = counters.get(type_name, 0)
            counters[type_name] = k + 1
            value = chosen[position] if chosen else DEFAULT_ARGS[type_name][k % len(DEFAULT_ARGS[type_name])]
            if qualifier in ("out", "inout"):
                setup.append(f"    {type_name} a{position} = {value};")
                args.append(f"a{position}")
                shown = shown or (type_name, f"a{position}")
            else:
                args.append(value)
        call = f"{self.function}({', '.join(args)})"
        body = setup
        if self.returns == "void":
            assert shown is not None, self.label
            body += [f"    {call};", f"    {shown[0]} r = {shown[1]};"]
            result_type = shown[0]
        else:
            body.append(f"    {self.returns} r = {call};")
            result_type = self.returns
        return f"vec4 {self.name}(vec2 uv) {{\n" + "\n".join(body) + f"\n    return {SHOW[result_type]};\n}}\n"


def source_of(file: RealFile) -> str:
    """The verbatim text the library puts together: its prelude files, then the file."""
    return "\n".join((REAL / f"{name}.glsl").read_text() for name in (*file.prelude, file.name))


def resolved_source(file: RealFile, text: str) -> str:
    """``text`` as three.js hands it to the GL compiler: its defines first, each
    ``#include <chunk>`` replaced by the chunk (the ground truth's view of the same file)."""
    def chunk(match: re.Match[str]) -> str:
        return (REAL / f"{file.includes[match.group(1)]}.glsl").read_text()

    defines = "".join(f"#define {name} {value}\n" for name, value in file.defines.items())
    return defines + re.sub(r"^[ \t]*#include\s*<(\w+)>[ \t]*$", chunk, text, flags=re.M)


def probes_of(file: RealFile, start: int = 0) -> list[Probe]:
    seen, probes = set(), []
    for match in DEFINITION.finditer((REAL / f"{file.name}.glsl").read_text()):
        returns, function, raw = match.groups()
        raw = re.sub(r"/\*.*?\*/", "", raw).strip()
        parameters = []
        for part in [p for p in raw.split(",") if p.strip() and p.strip() != "void"]:
            words = part.split()
            qualifier = "inout" if "inout" in words else "out" if "out" in words else "in"
            parameters.append((qualifier, next(w for w in words if w not in QUALIFIERS)))
        key = (function, tuple(parameters))
        if key in seen:  # the #ifdef / #else variants of one function
            continue
        seen.add(key)
        probes.append(Probe(file, start + len(probes), function, tuple(parameters), returns))
    return probes


def all_probes() -> list[Probe]:
    probes: list[Probe] = []
    for file in FILES:
        probes += probes_of(file, len(probes))
    return probes


def probed_source(file: RealFile, probes: list[Probe]) -> str:
    """The verbatim source with its probes after it."""
    return source_of(file) + "\n// --- probes (not part of the corpus file) ---\n" + "".join(p.glsl() for p in probes)
