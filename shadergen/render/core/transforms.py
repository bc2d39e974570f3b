"""Camera and transform math in the engine's convention: HLSL row vectors, `mul(p, M)`,
translation in row 3, D3D clip space (y up, z in [0, 1])."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Camera:
    """A view and a projection (row vectors: `p @ view @ proj`) and the eye position."""

    view: np.ndarray
    proj: np.ndarray
    position: np.ndarray

    @property
    def view_proj(self) -> np.ndarray:
        return self.view @ self.proj


def perspective(focal: float, aspect: float, near: float, far: float) -> np.ndarray:
    """D3D left-handed perspective, row vectors: view z in [near, far] -> clip z/w in [0, 1]."""
    q = far / (far - near)
    return np.array([[focal / aspect, 0, 0, 0],
                     [0, focal, 0, 0],
                     [0, 0, q, 1],
                     [0, 0, -near * q, 0]], dtype=np.float64)


def look_at(eye: np.ndarray, target: np.ndarray, up=(0.0, 1.0, 0.0)) -> np.ndarray:
    forward = target - eye
    forward = forward / np.linalg.norm(forward)
    right = np.cross(np.asarray(up, float), forward)
    if np.linalg.norm(right) < 1e-6:
        right = np.cross((0.0, 0.0, 1.0), forward)
    right /= np.linalg.norm(right)
    upward = np.cross(forward, right)
    view = np.eye(4)
    view[:3, 0], view[:3, 1], view[:3, 2] = right, upward, forward
    view[3, :3] = [-right @ eye, -upward @ eye, -forward @ eye]
    return view


def orthographic(width: float, height: float, near: float, far: float) -> np.ndarray:
    return np.array([[2 / width, 0, 0, 0], [0, 2 / height, 0, 0],
                     [0, 0, 1 / (far - near), 0], [0, 0, -near / (far - near), 1]])


def world_matrix(position, rotation_degrees, scale) -> np.ndarray:
    rx, ry, rz = np.radians(rotation_degrees)
    cx, sx, cy, sy, cz, sz = np.cos(rx), np.sin(rx), np.cos(ry), np.sin(ry), np.cos(rz), np.sin(rz)
    rot_x = np.array([[1, 0, 0], [0, cx, sx], [0, -sx, cx]])
    rot_y = np.array([[cy, 0, -sy], [0, 1, 0], [sy, 0, cy]])
    rot_z = np.array([[cz, sz, 0], [-sz, cz, 0], [0, 0, 1]])
    matrix = np.eye(4)
    matrix[:3, :3] = np.diag(np.broadcast_to(np.asarray(scale, float), 3)) @ rot_x @ rot_y @ rot_z
    matrix[3, :3] = position
    return matrix


def bone_palette(bend_degrees: float, pivot_y: float, count: int = 64) -> np.ndarray:
    """Bone 0 at rest, bone 1 bent about z around `pivot_y`; the rest identity."""
    palette = np.tile(np.eye(4), (count, 1, 1))
    angle = np.radians(bend_degrees)
    c, s = np.cos(angle), np.sin(angle)
    bend = np.eye(4)
    bend[:2, :2] = [[c, s], [-s, c]]
    to_pivot, back = np.eye(4), np.eye(4)
    to_pivot[3, 1], back[3, 1] = -pivot_y, pivot_y
    palette[1] = to_pivot @ bend @ back
    return palette


def scene_camera(position, target, fov_degrees: float, aspect: float, near: float,
                 far: float) -> Camera:
    """A perspective camera at `position` looking at `target`; `fov_degrees` vertical."""
    focal = 1.0 / np.tan(np.radians(fov_degrees) / 2)
    return Camera(look_at(position, target), perspective(focal, aspect, near, far), position)


def shadow_camera(direction, center, radius: float) -> Camera:
    """An orthographic camera along a directional light that sees a sphere (center, radius)."""
    center = np.asarray(center, float)
    direction = np.asarray(direction, float)
    direction = direction / np.linalg.norm(direction)
    eye = center - direction * radius * 2
    view = look_at(eye, center, up=(0.0, 0.0, 1.0) if abs(direction[1]) > 0.99
                   else (0.0, 1.0, 0.0))
    return Camera(view, orthographic(2 * radius, 2 * radius, radius * 0.5, radius * 3.5), eye)
