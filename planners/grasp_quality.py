"""The grasp matrix and the Grasp Isotropy Index (thesis ch. 3.2.1, SynGrasp's formulation).

For contacts c_i (m, object frame) with inward unit normals n_i on an object whose reference
point is o, SynGrasp builds G = G̃·Hᵀ: G̃ (6 × 6n) stacks, per contact, the block
[[I₃, 0], [S(c_i − o), I₃]] that maps a contact wrench to the object wrench (S the skew
matrix, so S(r)·f = r × f); H selects what each contact transmits:

- ``hard_finger`` (point contact with friction): the three force components — G is 6 × 3n,
  column block i = [[I₃], [S(c_i − o)]];
- ``soft_finger``: the force plus the torsional moment about the normal — G is 6 × 4n,
  with the extra column [0; n_i].

GII = σ_min(G) / σ_max(G) = √λ_min(G Gᵀ) / √λ_max(G Gᵀ): 1 for an isotropic grasp, 0 for a
singular one (too few contacts, or contacts that cannot resist some object wrench). Forces are
in N and moments in N·m, so a characteristic length ``scale_m`` (default: the largest contact
distance from o) divides the moment rows, making the index independent of the object's size.
Everything is vectorised; ``gii_batch`` evaluates many grasps of the same contact count at once.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

ContactModel = Literal["hard_finger", "soft_finger"]


def skew(r: np.ndarray) -> np.ndarray:
    """Skew matrices S(r) (…, 3, 3) with S(r) @ f = r × f."""
    r = np.asarray(r, dtype=float)
    z = np.zeros(r.shape[:-1])
    x, y, w = r[..., 0], r[..., 1], r[..., 2]
    return np.stack([np.stack([z, -w, y], -1), np.stack([w, z, -x], -1), np.stack([-y, x, z], -1)], -2)


def grasp_matrix(
    contacts_m: np.ndarray,
    normals: np.ndarray,
    origin_m: np.ndarray | None = None,
    model: ContactModel = "hard_finger",
    scale_m: float | None = None,
) -> np.ndarray:
    """G for contacts (n, 3) and inward normals (n, 3), about ``origin_m`` (default: the
    contacts' centroid); moment rows divided by ``scale_m`` (see the module doc)."""
    c = np.asarray(contacts_m, dtype=float).reshape(-1, 3)
    n = np.asarray(normals, dtype=float).reshape(-1, 3)
    o = c.mean(axis=0) if origin_m is None else np.asarray(origin_m, dtype=float)
    r = c - o
    if scale_m is None:
        scale_m = float(np.max(np.linalg.norm(r, axis=1))) if len(r) else 1.0
    scale_m = max(scale_m, 1e-9)
    k = len(c)
    top = np.broadcast_to(np.eye(3), (k, 3, 3))  # forces
    bottom = skew(r) / scale_m  # moments of those forces
    blocks = np.concatenate([top, bottom], axis=1)  # (k, 6, 3)
    if model == "soft_finger":
        torsion = np.concatenate([np.zeros((k, 3)), n / np.linalg.norm(n, axis=1, keepdims=True)], axis=1)
        blocks = np.concatenate([blocks, torsion[:, :, None]], axis=2)  # (k, 6, 4)
    return blocks.transpose(1, 0, 2).reshape(6, -1)


def gii(G: np.ndarray) -> float:
    """Grasp Isotropy Index √λmin(GGᵀ)/√λmax(GGᵀ) of one grasp matrix (0 if G is empty)."""
    if G.size == 0:
        return 0.0
    lam = np.linalg.eigvalsh(G @ G.T)
    top = float(lam[-1])
    return float(np.sqrt(max(lam[0], 0.0) / top)) if top > 0 else 0.0


def gii_batch(Gs: np.ndarray) -> np.ndarray:
    """GII of a stack of grasp matrices (b, 6, m)."""
    lam = np.linalg.eigvalsh(Gs @ np.swapaxes(Gs, 1, 2))
    top = lam[:, -1]
    return np.where(top > 0, np.sqrt(np.clip(lam[:, 0], 0.0, None) / np.where(top > 0, top, 1.0)), 0.0)


def grasp_matrix_batch(
    contacts_m: np.ndarray, origin_m: np.ndarray, scale_m: float, mask: np.ndarray | None = None
) -> np.ndarray:
    """Hard-finger G for a batch of grasps: contacts (b, k, 3) about one ``origin_m``, moment
    rows divided by ``scale_m``; ``mask`` (b, k) zeroes the columns of absent contacts."""
    c = np.asarray(contacts_m, dtype=float)
    b, k, _ = c.shape
    r = c - np.asarray(origin_m, dtype=float)
    top = np.broadcast_to(np.eye(3), (b, k, 3, 3))
    blocks = np.concatenate([top, skew(r) / max(scale_m, 1e-9)], axis=2)  # (b, k, 6, 3)
    if mask is not None:
        blocks = blocks * np.asarray(mask, dtype=float)[:, :, None, None]
    return blocks.transpose(0, 2, 1, 3).reshape(b, 6, 3 * k)
