"""The light pre-pass reference renderer (renderer.py; lighting.py is its light buffer)."""

from shadergen.render.gi import GI_OPTIONS
from shadergen.render.registry import RendererInfo, RendererOption, int_range
from shadergen.render.ssao.methods import AO_OPTION
from shadergen.render.vct.settings import VOXELS_OPTION

RENDERER = RendererInfo(
    name="light-pre-pass",
    aliases=("lpp",),
    summary="the light pre-pass: G-buffer, light buffer, material pass; transparent "
            "surfaces forward on top",
    passes={"opaque": ("gbuffer", "material"), "alphatest": ("gbuffer", "material"),
            "transparent": ("forward",)},
    shadow_pass="depth",
    aovs=("color", "normal", "depth", "light", "albedo", "ao", "indirect", "voxels"),
    options=(RendererOption("shadow-size", int_range(16, 8192), 256,
                            "shadow map size in texels (default 256)"), AO_OPTION, *GI_OPTIONS,
             VOXELS_OPTION),
    factory="shadergen.render.lpp.renderer:LightPrePass",
)
