"""Write the browser demo's foam texture, ``examples/web/foam.png``, from the procedural generator.

The pattern is :func:`watergraph.harness.foam_texture.foam_texture` (seeded, tiling seamlessly;
see that module), written as an 8-bit RGBA PNG with Pillow, the image library watergraph already
uses. ``tests/test_foam.py`` checks that the committed PNG holds exactly what this script writes.

    python examples/web/make_foam_texture.py [OUT.png]
"""

from __future__ import annotations

import sys
from pathlib import Path

from watergraph.files import png_bytes, write_bytes_atomically
from watergraph.harness.foam_texture import FOAM_TEXTURE_SIZE, foam_texture

DEFAULT_OUT = Path(__file__).resolve().parent / "foam.png"


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else DEFAULT_OUT
    write_bytes_atomically(out, png_bytes(foam_texture(FOAM_TEXTURE_SIZE)))
    print(f"wrote {out} ({FOAM_TEXTURE_SIZE}x{FOAM_TEXTURE_SIZE})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
