"""Image differences between a backend's render and the NumPy reference, and the tolerance test.

Default tolerance, tighter than the anchors we compare with (three.js e2e allows 0.1% of pixels
past pixelmatch 0.1; Filament 5/255 on 0.1%): at least 99.9% of pixels within 1/255 on every
channel, no channel of any pixel off by more than 8/255, and a mean FLIP error <= 0.005.
Why these numbers hold: every backend reads the same 8-bit colour and float32 depth texels and
computes in float32, so what remains is last-bit arithmetic and the drivers' own error, except along
rare discontinuities (a shadow edge, an SSR hit flipping to a miss), which the 0.1% allows.

The drivers' error, measured here by ``bench/driver_error.py`` against float64 (256 samples each):

==================  ===================  ===================  ============================
backend             sin/cos/tan |x|<=100  exp2/log2/pow/sqrt   RGBA8 bilinear filter
==================  ===================  ===================  ============================
numpy (float32)     2.4e-7               1.0e-7               exact
moderngl, wgpu      2.2e-7               1.3e-7               1.00/255 (llvmpipe rounds the
(llvmpipe/lavapipe)                                           filtered value to 8 bits; up to
                                                              1.14/255 seen with repeat wrap)
Chromium, three.js  1.9e-4               1.4e-7               exact
(SwiftShader)
==================  ===================  ===================  ============================

SwiftShader (all four browser backends) also returns pi for ``atan2(-0.0, x)`` with x > 0, where
IEEE and the other backends give -0.0: a zero that is negative only by the sign of a product
(``-0.5 * 0.0``) flips the angle by pi there.

So an image whose value passes through sin() with a gain above about 20 (1.9e-4 x 20 = 1/255), or
filters a colour texture and amplifies it, is not within these limits on every backend; the
examples and op families are not such images. The differential fuzzer (``tests/fuzzing``) does not
loosen these limits for such graphs: it leaves out the pixels that this much driver error can move
(``tests/fuzzing/oracles.py``).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

DEFAULT_TOLERANCE = {"max_fraction_over": 0.001, "max_abs": 8.0 / 255.0, "flip_mean": 0.005}
OVER = 1.0 / 255.0
FLIP_MIN_SIZE = 8


@dataclass
class Comparison:
    max_abs: float
    mean_abs: float
    fraction_over: float  # of pixels with any channel more than 1/255 off
    psnr: float
    flip_mean: float | None
    nan_mismatch: int
    # the pixel with the largest channel error (the first such in row order), x and y from the top left
    # of the PNGs the report writes; both images' RGBA there (None for NaN), for where_to_look
    worst_pixel: tuple[int, int] = (0, 0)
    worst_reference: tuple[float | None, ...] = ()
    worst_test: tuple[float | None, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def compare(reference: np.ndarray, test: np.ndarray) -> Comparison:
    """Differences over all four channels; NaN in only one image counts as the worst error."""
    reference = np.asarray(reference, dtype=np.float64)
    test = np.asarray(test, dtype=np.float64)
    if reference.shape != test.shape:
        raise ValueError(f"shape {test.shape} differs from the reference {reference.shape}")
    both_nan = np.isnan(reference) & np.isnan(test)
    one_nan = np.isnan(reference) ^ np.isnan(test)
    diff = np.abs(np.nan_to_num(reference, nan=0.0) - np.nan_to_num(test, nan=0.0))
    diff[both_nan] = 0.0
    diff[one_nan] = np.inf
    per_pixel = diff.max(axis=-1)
    finite = np.where(np.isfinite(diff), diff, 1.0)
    mse = float(np.mean(finite**2))
    psnr = float("inf") if mse == 0 else float(10 * np.log10(1.0 / mse))
    row, column = np.unravel_index(int(np.argmax(per_pixel)), per_pixel.shape) if per_pixel.size else (0, 0)
    return Comparison(
        max_abs=float(per_pixel.max()),
        mean_abs=float(finite.mean()),
        fraction_over=float(np.mean(per_pixel > OVER)),
        psnr=psnr,
        flip_mean=flip_mean(reference, test),
        nan_mismatch=int(one_nan.any(axis=-1).sum()),
        worst_pixel=(int(column), int(row)),
        worst_reference=_pixel(reference, int(row), int(column)),
        worst_test=_pixel(test, int(row), int(column)),
    )


def _pixel(image: np.ndarray, row: int, column: int) -> tuple[float | None, ...]:
    if not image.size:
        return ()
    return tuple(None if np.isnan(v) else float(v) for v in image[row, column].reshape(-1))


def compare_reliable(reference: np.ndarray, test: np.ndarray, reliable: np.ndarray | None) -> Comparison:
    """:func:`compare` on the pixels ``reliable`` marks (H, W; None: all). The others are blanked in
    both images: a material's reference raster leaves out the pixels whose coverage or depth order a
    GPU may decide differently (``backends/numpy_raster.py``); the tolerance itself is unchanged."""
    if reliable is None:
        return compare(reference, test)
    keep = np.asarray(reliable, bool)[..., None]
    return compare(np.where(keep, reference, 0.0), np.where(keep, test, 0.0))


def flip_mean(reference: np.ndarray, test: np.ndarray) -> float | None:
    """Mean LDR FLIP error of the RGB channels (None if the flip-evaluator package is missing, or the image
    is smaller than :data:`FLIP_MIN_SIZE` on a side: FLIP's contrast-sensitivity and edge filters span
    several pixels at its default 67 pixels per degree, so on a strip of 1 or 3 pixels its mean measures
    the image border, not the difference; the per-pixel limits still apply there)."""
    if min(reference.shape[0], reference.shape[1]) < FLIP_MIN_SIZE:
        return None
    try:
        import flip_evaluator
    except ImportError:
        return None
    ref = np.clip(np.nan_to_num(reference[..., :3], nan=0.0), 0.0, 1.0).astype(np.float32)
    tst = np.clip(np.nan_to_num(test[..., :3], nan=0.0), 0.0, 1.0).astype(np.float32)
    _, mean, _ = flip_evaluator.evaluate(ref, tst, "LDR", applyMagma=False)
    return float(mean)


def tolerance_for(graph_tolerance: dict[str, float] | None, override: dict[str, float] | None = None
                  ) -> dict[str, float]:
    merged = dict(DEFAULT_TOLERANCE)
    merged.update(graph_tolerance or {})
    merged.update(override or {})
    return merged


def failures(comparison: Comparison, tolerance: dict[str, float]) -> list[str]:
    """Which limits a comparison breaks, in words (empty: within tolerance)."""
    broken = []
    if comparison.fraction_over > tolerance["max_fraction_over"]:
        limit = tolerance["max_fraction_over"]
        broken.append(f"{comparison.fraction_over:.4%} of pixels over 1/255 (limit {limit:.2%}, which leaves room "
                      "only for rare edge pixels: a wider difference is a real disagreement)")
    if comparison.max_abs > tolerance["max_abs"]:
        broken.append(f"max error {comparison.max_abs * 255:.2f}/255 (limit {tolerance['max_abs'] * 255:.1f}/255)")
    if comparison.flip_mean is not None and comparison.flip_mean > tolerance["flip_mean"]:
        broken.append(f"FLIP mean {comparison.flip_mean:.4f} (limit {tolerance['flip_mean']})")
    return broken


def _rgba(values: tuple[float | None, ...]) -> str:
    return "(" + ", ".join("NaN" if v is None else f"{v:.4f}" for v in values) + ")"


def where_to_look(comparison: Comparison, backend: str, diff_image: str | None = None) -> str:
    """The line a failed comparison adds to its problems: the worst pixel, where it is and both
    values there, and the difference image that shows the rest."""
    x, y = comparison.worst_pixel
    pairs = zip(comparison.worst_reference, comparison.worst_test, strict=True)
    errors = [float("inf") if a is None or b is None else abs(a - b) for a, b in pairs]
    channel = "rgba"[int(np.argmax(errors))] if errors else "?"
    worst = errors[int(np.argmax(errors))] if errors else 0.0
    off = "NaN in one image" if worst == float("inf") else f"off by {worst * 255:.2f}/255 in {channel}"
    look = f"; the rest is bright in {diff_image}" if diff_image else ""
    return (f"worst pixel x={x}, y={y} (from the top left): numpy {_rgba(comparison.worst_reference)}, "
            f"{backend} {_rgba(comparison.worst_test)}, {off}{look}")


def heat_map(reference: np.ndarray, test: np.ndarray, gain: float = 32.0) -> np.ndarray:
    """An amplified difference image: black = equal, white = off by 1/gain or more (NaN: magenta)."""
    diff = np.abs(np.nan_to_num(reference, nan=0.0) - np.nan_to_num(test, nan=0.0)).max(axis=-1)
    level = np.clip(diff * gain, 0.0, 1.0)
    image = np.stack([level, level * level, level**0.5 * 0.6, np.ones_like(level)], axis=-1)
    mismatch = (np.isnan(reference) ^ np.isnan(test)).any(axis=-1)
    image[mismatch] = [1.0, 0.0, 1.0, 1.0]
    return image.astype(np.float32)
