"""The knobs of voxel cone tracing, with the defaults the renderer and the benchmark use."""

from __future__ import annotations

import math
from dataclasses import dataclass

from shadergen.render.registry import RendererOption

VOXEL_CHOICES = (16, 32, 64, 128, 256)
MIP_MODES = ("aniso", "iso")
ANISO_KERNELS = ("optimized", "simple")


@dataclass(frozen=True)
class VctSettings:
    """Grid, cones and marching of one VCT frame."""

    voxels: int = 64            # N: the volume is N^3 voxels over the scene's bounding cube
    cones: int = 24             # diffuse cones, spread cosine-weighted over the hemisphere
    mips: str = "aniso"         # "aniso" (6 directions) or "iso"
    aniso_kernel: str = "optimized"  # or "simple" (the straightforward one, for comparison)
    resolution: int = 4         # trace at 1/resolution of the frame, then upsampled
    step: float = 0.75          # march step as a fraction of the sample's footprint
    start: float = 1.5          # cone origins this many voxels off the surface
    footprint: float = 0.33     # the mip footprint stays below this times the height
    ao_distance: float = 0.5    # occlusion counted within this distance (scene units)
    emission_scale: float = 4.0  # the voxelize pass stores emission / this in 8 bits
    upsample_tolerance: float = 0.1  # relative view-depth difference of the upsampling
    upsample_crease: float = 0.8     # the upsampling ignores texels whose normal is further off

    def __post_init__(self) -> None:
        if self.voxels not in VOXEL_CHOICES:
            raise ValueError(f"voxels must be one of {VOXEL_CHOICES}")
        if not 1 <= self.cones <= 32:
            raise ValueError("cones must be from 1 to 32")
        if self.mips not in MIP_MODES or self.aniso_kernel not in ANISO_KERNELS:
            raise ValueError(f"mips must be one of {MIP_MODES}")
        if not 1 <= self.resolution <= 4:
            raise ValueError("resolution must be a divisor from 1 to 4")

    @property
    def tan_half_aperture(self) -> float:
        """Cones of equal solid angle 2 pi / cones: cos(theta) = 1 - 1 / cones."""
        cosine = 1.0 - 1.0 / self.cones
        return math.tan(math.acos(max(cosine, 1e-3)))

    @property
    def levels(self) -> int:
        """Mip levels of the base volume: N^3 down to 2^3."""
        return int(math.log2(self.voxels))


def cone_axes(count: int, tan_half: float = 0.0) -> list[tuple[float, float, float]]:
    """`count` tangent-space axes (z up) spread cosine-weighted over the hemisphere: a
    golden-angle spiral on the unit disk lifted to the hemisphere (Malley), so each stands
    for the same share of irradiance.  The disk is shrunk so that no axis is lower than
    the half aperture (atan `tan_half`) above the horizon: a cone reaching below it would
    gather the surface's own voxels."""
    golden = math.pi * (3.0 - math.sqrt(5.0))
    reach = math.cos(math.atan(tan_half))  # sin of the highest axis angle from the normal
    axes = []
    for i in range(count):
        radius = reach * math.sqrt((i + 0.5) / count)
        angle = i * golden
        axes.append((radius * math.cos(angle), radius * math.sin(angle),
                     math.sqrt(max(0.0, 1.0 - radius * radius))))
    return axes


def voxel_choice(text: str) -> int:
    value = int(text)
    if value not in VOXEL_CHOICES:
        raise ValueError(text)
    return value


voxel_choice.__name__ = "voxel resolution (" + ", ".join(map(str, VOXEL_CHOICES)) + ")"

# The light pre-pass's `--voxels N` (with `--gi vct`: render/gi.py has `--gi`).
VOXELS_OPTION = RendererOption("voxels", voxel_choice, 64,
                               "voxel cone tracing: voxels along each axis (default 64)")
