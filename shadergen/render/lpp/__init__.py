"""The light pre-pass reference renderer (renderer.py; lighting.py is its light buffer)."""

from shadergen.render.registry import RendererInfo, RendererOption, int_range

RENDERER = RendererInfo(
    name="light-pre-pass",
    aliases=("lpp",),
    summary="the light pre-pass: G-buffer, light buffer, material pass; transparent "
            "surfaces forward on top",
    passes={"opaque": ("gbuffer", "material"), "alphatest": ("gbuffer", "material"),
            "transparent": ("forward",)},
    shadow_pass="depth",
    aovs=("color", "normal", "depth", "light", "albedo"),
    options=(RendererOption("shadow-size", int_range(16, 8192), 256,
                            "shadow map size in texels (default 256)"),),
    factory="shadergen.render.lpp.renderer:LightPrePass",
)
