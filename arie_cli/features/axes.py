"""Candidate axes of a body and local frames along them.

Candidates come from the body's fitted surface patches (:mod:`.patches`): the axis of every
cylinder or cone patch and the normal of every large planar patch; the principal axes of the
surface are added as a fallback. A candidate is scored by the fraction of surface area on
patches aligned with it -- planes parallel or perpendicular to it, cylinders and cones coaxial
-- which is 1.0 for any prism or stepped shaft along its axis, however it is tessellated.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from arie_cli import tolerances as tol
from arie_cli.features.patches import surface_of, weighted_outer_sum


@dataclass(frozen=True)
class Candidate:
    """``axis`` (3,) unit vector in input coordinates; ``score`` in [0, 1]; ``curved``: from a
    cylinder/cone patch; ``area`` of the patch that proposed it (mm^2)."""

    axis: np.ndarray
    score: float
    curved: bool
    area: float


def candidate_axes(body, max_planar: int = 12) -> list[Candidate]:
    """Scored candidate axes (best first) of a closed body (:class:`arie_cli.ingest.Body`)."""
    normals, area = body.face_normals_areas()
    total = float(area.sum())
    surf = surface_of(body)
    curved, planar = [], []
    for p in surf.patches:
        if p.area <= 1e-6 * total:
            continue
        if p.kind in ("cylinder", "cone"):
            curved.append((p.area, p.axis))
        elif p.kind == "plane":
            planar.append((p.area, p.normal))
    planar.sort(key=lambda t: -t[0])
    raw = [(wa, ax, True) for wa, ax in sorted(curved, key=lambda t: -t[0])]
    raw += [(wa, ax, False) for wa, ax in planar[:max_planar]]
    # fallback: principal directions of the surface (area-weighted face centroids)
    cen = body.face_centroids()
    c = cen - (area[:, None] * cen).sum(axis=0) / total
    cov = weighted_outer_sum(area, c) / total
    raw += [(0.0, v, False) for v in np.linalg.eigh(cov)[1].T]
    out: list[Candidate] = []
    for wa, ax, is_curved in raw:
        ax = canonical(ax)
        if any(abs(float(ax @ c.axis)) > 1.0 - 1e-6 for c in out):
            continue
        out.append(Candidate(ax, axis_score(surf, total, ax), is_curved, wa))
    out.sort(key=lambda c: (-round(c.score, 6), -c.curved, -c.area))
    return out


def axis_score(surf, total: float, axis: np.ndarray) -> float:
    """Area fraction of patches aligned with ``axis``: planes whose normal is parallel or
    perpendicular to it, cylinders and cones whose axis is parallel to it."""
    ok = 0.0
    s = tol.AXIS_ALIGN_RAD
    for p in surf.patches:
        if p.kind == "plane":
            d = abs(float(p.normal @ axis))
            if d < s or d > 1.0 - 0.5 * s * s:
                ok += p.area
        elif p.kind in ("cylinder", "cone"):
            if abs(float(p.axis @ axis)) > 1.0 - 0.5 * s * s:
                ok += p.area
    return float(ok / total)


def canonical(v) -> np.ndarray:
    """Unit vector with a deterministic sign (first significant component positive)."""
    v = np.asarray(v, dtype=np.float64)
    v = v / np.linalg.norm(v)
    for c in v:
        if abs(c) > 1e-9:
            return v if c > 0 else -v
    return v


def basis(axis: np.ndarray, x_hint: np.ndarray | None = None) -> np.ndarray:
    """Rotation (3, 3) whose rows are X, Y, Z of a right-handed frame with Z = ``axis``.

    X is ``x_hint`` projected on the plane normal to Z (default: see :func:`input_x_hint`).
    """
    z = np.asarray(axis, dtype=np.float64)
    z = z / np.linalg.norm(z)
    h = input_x_hint(z) if x_hint is None else np.asarray(x_hint, dtype=np.float64)
    x = h - (h @ z) * z
    if np.linalg.norm(x) < 1e-6:
        h = input_x_hint(z)
        x = h - (h @ z) * z
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return np.stack([x, y, z])


def input_x_hint(z: np.ndarray) -> np.ndarray:
    """Input X projected on the plane normal to ``z`` (input Y if X is along ``z``)."""
    for e in (np.array([1.0, 0, 0]), np.array([0, 1.0, 0])):
        p = e - (e @ z) * z
        if np.linalg.norm(p) > 1e-3:
            return p / np.linalg.norm(p)
    return np.array([0, 0, 1.0])


def to_local(vertices: np.ndarray, rot: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """Input points (n, 3) -> local frame with rows of ``rot`` as axes and ``origin`` (mm)."""
    return (np.asarray(vertices) - origin) @ rot.T


def frame_matrix(rot: np.ndarray, origin: np.ndarray) -> tuple[tuple[float, ...], ...]:
    """4x4 matrix (as nested tuples) mapping input coordinates to the local frame."""
    m = np.eye(4)
    m[:3, :3] = rot
    m[:3, 3] = -rot @ origin
    return tuple(tuple(float(x) for x in row) for row in m)
