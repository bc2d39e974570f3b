"""The light pre-pass lighting: the light buffer from the G-buffer, in numpy.

Blinn-Phong of every light from normal, glossiness and the position rebuilt from
depth, directional shadows with 3x3 PCF and slope-scaled bias -> the light buffer
(rgb: ambient + diffuse light, a: specular intensity).  This is renderer code, not a
surface pass, so it is numpy over the read-back G-buffer rather than hand-written GLSL.
"""

from __future__ import annotations

import numpy as np

from shadergen.render.core.scene_file import RenderScene
from shadergen.render.core.transforms import Camera


def accumulate(scene: RenderScene, camera: Camera, gbuffer: np.ndarray, depth: np.ndarray,
               shadow, visibility: np.ndarray | None = None) -> np.ndarray:
    """The light buffer, (h, w, 4) float32; `shadow` is (depth, light view-proj) or None;
    `visibility` (h, w), ambient occlusion, multiplies the ambient term."""
    height, width = depth.shape
    covered = depth < 1.0
    normal = gbuffer[..., :3] * 2.0 - 1.0
    normal /= np.maximum(np.linalg.norm(normal, axis=-1, keepdims=True), 1e-8)
    gloss = np.maximum(gbuffer[..., 3] * 255.0, 1.0)
    world = _positions(depth, np.linalg.inv(camera.view_proj))
    view = camera.position - world
    view /= np.maximum(np.linalg.norm(view, axis=-1, keepdims=True), 1e-8)
    light = np.zeros((height, width, 4))
    light[..., :3] = scene.ambient
    if visibility is not None:
        light[..., :3] *= visibility[..., None]
    for source in scene.lights:
        if source.kind == "directional":
            to_light = np.broadcast_to(-np.asarray(source.direction, float), world.shape)
            to_light = to_light / np.linalg.norm(to_light, axis=-1, keepdims=True)
            attenuation = np.ones((height, width))
        else:
            offset = np.asarray(source.position, float) - world
            distance = np.linalg.norm(offset, axis=-1)
            to_light = offset / np.maximum(distance[..., None], 1e-8)
            attenuation = np.clip(1.0 - distance / source.range, 0.0, 1.0) ** 2
        ndl = np.clip(np.sum(normal * to_light, axis=-1), 0.0, 1.0)
        half = to_light + view
        half /= np.maximum(np.linalg.norm(half, axis=-1, keepdims=True), 1e-8)
        specular = np.clip(np.sum(normal * half, axis=-1), 0, 1) ** gloss * ndl
        visible = attenuation
        if source.kind == "directional" and source.shadow and shadow is not None:
            visible = visible * _shadowed(world, ndl, *shadow)
        color = np.asarray(source.color, float)
        light[..., :3] += color * (ndl * visible)[..., None]
        light[..., 3] += specular * visible * float(color @ [0.2126, 0.7152, 0.0722])
    light[~covered] = 0.0
    return light.astype(np.float32)


def _positions(depth: np.ndarray, view_proj_inv: np.ndarray) -> np.ndarray:
    """World positions from depth (GL window depth of D3D clip z: z_ndc = 2 d - 1)."""
    height, width = depth.shape
    x = (np.arange(width) + 0.5) / width * 2 - 1
    y = 1 - (np.arange(height) + 0.5) / height * 2
    xs, ys = np.meshgrid(x, y)
    clip = np.stack([xs, ys, 2.0 * depth - 1.0, np.ones_like(xs)], axis=-1)
    world = clip @ view_proj_inv
    return world[..., :3] / world[..., 3:4]


def _shadowed(world: np.ndarray, ndl: np.ndarray, shadow: np.ndarray,
              light_view_proj: np.ndarray) -> np.ndarray:
    """Fraction lit: 3x3 PCF with a slope-scaled bias (steeper -> larger)."""
    clip = np.concatenate([world, np.ones(world.shape[:-1] + (1,))], axis=-1) @ light_view_proj
    ndc = clip[..., :3] / clip[..., 3:4]
    size = shadow.shape[0]
    u = (ndc[..., 0] * 0.5 + 0.5) * size
    v = (0.5 - ndc[..., 1] * 0.5) * size
    depth = 0.5 * ndc[..., 2] + 0.5
    slope = np.sqrt(np.maximum(1.0 - ndl ** 2, 0.0)) / np.maximum(ndl, 0.05)
    bias = 0.0015 + 0.003 * np.minimum(slope, 10.0)
    lit = np.zeros_like(depth)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            iu = np.clip((u + dx).astype(int), 0, size - 1)
            iv = np.clip((v + dy).astype(int), 0, size - 1)
            lit += (depth - bias <= shadow[iv, iu])
    outside = (u < 0) | (u >= size) | (v < 0) | (v >= size)
    return np.where(outside, 1.0, lit / 9.0)


