"""The forward reference renderer: every surface with the `forward` pass (renderer.py)."""

from shadergen.render.gi import GI_OPTIONS
from shadergen.render.registry import RendererInfo
from shadergen.render.ssao.methods import AO_OPTION

RENDERER = RendererInfo(
    name="forward",
    summary="the forward pass only (its built-in lighting: every light of the scene)",
    passes={"opaque": ("forward",), "alphatest": ("forward",), "transparent": ("forward",)},
    # The build has always added `depth` for shadow casters in a shadowed scene; the
    # forward path does not draw shadows (yet), so a frame never draws it.
    shadow_pass="depth",
    aovs=("color", "ao"),
    options=(AO_OPTION, *GI_OPTIONS),
    factory="shadergen.render.forward.renderer:Forward",
)
