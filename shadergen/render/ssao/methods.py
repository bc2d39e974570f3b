"""The AO methods by name, and the knobs every method shares.

A method is a kernel (the article's paired-angle AO or the GTAO-style horizon
integral) with its defines and the chain around it (AO resolution, blur,
upsampling).  `exact`, `linear` and `quadratic` are the article's depth-only
recipe with its three arc-cosines: 6 pairs, 16 rotations over a 4x4 block, half
resolution, no blur (nearest upsampling).  The others are measured beside them;
`gtao-fast*` are the three-pass chains laid out for a CPU rasteriser (README).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from shadergen.render.registry import RendererOption

ACOS_MODES = {"exact": 0, "linear": 1, "quadratic": 2, "polynomial": 3}
KERNELS = {"angle": "angle_ao.ps.hlsl", "gtao": "gtao.ps.hlsl",
           "gtao-fast": "gtao_fast.ps.hlsl"}
# common.hlsli POSITION_SOURCE: prepared view positions and normals (RGBA32F each), the
# full-resolution window depth and G-buffer read directly, or prepared view z (R32F)
POSITIONS = {"prepared": 0, "direct": 1, "view-z": 2}


@dataclass(frozen=True)
class AoMethod:
    """One AO chain: which kernel with which defines, at which resolution, filtered how."""

    name: str
    kernel: str = "angle"        # angle | gtao
    acos: str = "exact"          # exact | linear | quadratic | polynomial
    normals: bool = False        # angle: clamp the angles to the normal's tangent plane
    pairs: int = 6               # angle: sample pairs per pixel
    slices: int = 2              # gtao: directions per pixel
    steps: int = 3               # gtao: samples per side of a slice
    rotations: int = 16          # pattern rotations over the 4x4 block (1, 2, 4, 8 or 16)
    scale: int = 2               # AO resolution = full / scale
    blur: bool = False           # depth-aware blur at AO resolution (5x5 separable, or box)
    blur_plane: bool = True      # blur weights: distance to the tangent plane (else depth)
    blur_box: bool = False       # the blur as one 4x4 box pass by gathers (depth weights)
    blur_quads: bool = False     # gtao-fast box: the kernel's 2x2 quad mean, then 4 reads
    depth_normals: bool = False  # gtao-fast: normals from the depth's derivatives (else G-buffer)
    bilateral_upsample: bool = False  # depth-aware upsampling (else nearest)
    # how the chain is laid out (the same AO, cheaper on llvmpipe; see chain.py):
    positions: str = "prepared"  # what the kernels read per sample (POSITIONS, chain.py)
    half_float: bool = False     # AO targets, normals and output 16-bit float (else 32-bit)
    gather: bool = False         # bilateral upsampling reads its four texels by gathers

    def default_layout(self) -> AoMethod:
        """This chain with the layout knobs at their defaults: the reference it must match."""
        return replace(self, name=f"{self.name} (default layout)", positions="prepared",
                       half_float=False, gather=False)

    def needs_normals(self) -> bool:
        """Whether the kernel or the blur reads normals (else no pass need write them)."""
        if self.blur and self.blur_plane and not self.blur_box:
            return True
        return self.normals or (self.kernel != "angle" and not self.depth_normals)

    def quad_average(self) -> bool:
        """Whether the kernel averages its 2x2 quads for the four-read box (blur_quads)."""
        return self.kernel == "gtao-fast" and self.blur and self.blur_box and self.blur_quads

    def pass_defines(self) -> dict[str, int]:
        """The defines every AO-resolution pass shares."""
        return {"POSITION_SOURCE": POSITIONS[self.positions], "AO_SCALE": self.scale}

    def kernel_defines(self) -> dict[str, int]:
        defines = {"ACOS_MODE": ACOS_MODES[self.acos], "ROTATIONS": self.rotations,
                   **self.pass_defines()}
        if self.kernel == "angle":
            defines |= {"PAIRS": self.pairs, "USE_NORMALS": int(self.normals)}
        else:
            defines |= {"SLICES": self.slices, "STEPS": self.steps}
            if self.kernel == "gtao-fast":
                # one slice's estimate can exceed 1 (its mean over slices cannot): a blur
                # that averages first clamps after
                defines |= {"DEPTH_NORMALS": int(self.depth_normals),
                            "CLAMP_VISIBILITY": int(not (self.blur and self.blur_box)),
                            "QUAD_AVERAGE": int(self.quad_average())}
        return defines

    def samples(self) -> int:
        """Position reads per AO pixel (the kernel's cost driver)."""
        return 2 * self.pairs if self.kernel == "angle" else 2 * self.slices * self.steps


@dataclass(frozen=True)
class AoParameters:
    """The scene-level knobs (scene file `[ao]`), in view-space units and AO pixels."""

    radius: float = 0.5
    far_start: float | None = None   # depth difference where replacing starts (radius)
    far_end: float | None = None     # ... and where a sample counts as far (2 radius)
    max_radius_screen: float = 0.2   # largest sampling radius, a fraction of image height
    min_radius_pixels: float = 1.0
    blur_tolerance: float = 0.05     # bilateral: plane distance / depth for zero weight

    def far_range(self) -> tuple[float, float]:
        start = self.radius if self.far_start is None else self.far_start
        end = 2 * self.radius if self.far_end is None else self.far_end
        return start, max(end, start + 1e-6)


_ARTICLE = AoMethod("exact")
_FILTERED = {"blur": True, "bilateral_upsample": True}
_LEAN = {"positions": "direct", "half_float": True}

METHODS: dict[str, AoMethod] = {m.name: m for m in (
    _ARTICLE,
    replace(_ARTICLE, name="linear", acos="linear"),
    replace(_ARTICLE, name="quadratic", acos="quadratic"),
    replace(_ARTICLE, name="polynomial", acos="polynomial"),
    replace(_ARTICLE, name="exact-normals", normals=True),
    replace(_ARTICLE, name="normals-4pairs", acos="polynomial", normals=True, pairs=4),
    replace(_ARTICLE, name="exact-blur", **_FILTERED),
    replace(_ARTICLE, name="poly-normals-blur", acos="polynomial", normals=True, **_FILTERED),
    replace(_ARTICLE, name="poly-normals-blur-4pairs", acos="polynomial", normals=True,
            pairs=4, **_FILTERED),
    replace(_ARTICLE, name="poly-normals-blur-full", acos="polynomial", normals=True, scale=1,
            **_FILTERED),
    AoMethod("gtao-raw", kernel="gtao", acos="polynomial", bilateral_upsample=True),
    AoMethod("gtao-lite", kernel="gtao", acos="polynomial", steps=2, bilateral_upsample=True),
    AoMethod("gtao", kernel="gtao", acos="polynomial", **_FILTERED),
    AoMethod("gtao-2x4", kernel="gtao", acos="polynomial", steps=4, **_FILTERED),
    AoMethod("gtao-2x8", kernel="gtao", acos="polynomial", steps=8, **_FILTERED),
    AoMethod("gtao-full", kernel="gtao", acos="polynomial", scale=1, **_FILTERED),
    # the same AO (to the 16-bit rounding) laid out for a CPU rasteriser: no prepare pass
    # (samples read the depth itself), 16-bit targets; the gtao ones blur by depth and
    # upsample nearest
    replace(_ARTICLE, name="exact-lean", **_LEAN),
    AoMethod("gtao-lite-lean", kernel="gtao", acos="polynomial", steps=2, **_LEAN),
    AoMethod("gtao-lean", kernel="gtao", acos="polynomial", blur=True, blur_plane=False,
             **_LEAN),
    AoMethod("gtao-2x4-lean", kernel="gtao", acos="polynomial", steps=4, blur=True,
             blur_plane=False, **_LEAN),
    # gtao_fast.ps.hlsl: the GTAO integral with lean per-sample arithmetic, one slice per
    # pixel (the 4x4 rotations are the slices), normals from the depth's derivatives; the
    # 4x4 depth-aware box as the kernel's 2x2 quad mean and a four-read pass (or, -box,
    # one pass of gathers): the half-resolution chain of three passes
    AoMethod("gtao-fast", kernel="gtao-fast", acos="polynomial", slices=1, steps=3,
             depth_normals=True, blur=True, blur_box=True, blur_quads=True, **_LEAN),
    AoMethod("gtao-fast-box", kernel="gtao-fast", acos="polynomial", slices=1, steps=3,
             depth_normals=True, blur=True, blur_box=True, **_LEAN),
    AoMethod("gtao-fast-1x4", kernel="gtao-fast", acos="polynomial", slices=1, steps=4,
             depth_normals=True, blur=True, blur_box=True, blur_quads=True, **_LEAN),
    AoMethod("gtao-fast-1x6", kernel="gtao-fast", acos="polynomial", slices=1, steps=6,
             depth_normals=True, blur=True, blur_box=True, blur_quads=True, **_LEAN),
)}



def ao_choice(text: str) -> str:
    """`--ao`'s type: a method name, or "none" to turn the scene's `[ao] method` off."""
    if text != "none" and text not in METHODS:
        raise ValueError(text)
    return text


ao_choice.__name__ = "AO method (none, " + ", ".join(METHODS) + ")"

# The renderers' `--ao METHOD` option (None: the scene's `[ao] method`, if any).
AO_OPTION = RendererOption("ao", ao_choice, None,
                           "ambient occlusion on the ambient term: " + ", ".join(METHODS)
                           + "; 'none' turns the scene's [ao] method off")
