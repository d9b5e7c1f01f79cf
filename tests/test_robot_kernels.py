"""The robot's compiled kernels against NumPy references written out here.

References: the module chain as the product of constant-curvature sections
(:func:`tendrilsim.kinematics.section_transforms`, the definition in ``robot/_chain.py``'s
docstring).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tendrilsim.kinematics import section_transforms
from tendrilsim.robot._chain import ModuleChain


def _reference_frames(
    base: np.ndarray, theta: np.ndarray, lengths: np.ndarray, hinges: np.ndarray
) -> np.ndarray:
    """``H_j = F_j Tz(h_j) R_j``, ``F_{j+1} = H_j Tz(l_j - h_j)`` as 4x4 products, with ``R_j``
    the rotation of a section of bending angle ``theta[j, 0]`` in the plane 0, times that of
    ``theta[j, 1]`` in the plane pi/2 (two hinges)."""
    n, H = theta.shape
    R = section_transforms(theta[:, 0], 1.0, 0.0)
    R[:, :3, 3] = 0.0
    if H == 2:
        Rb = section_transforms(theta[:, 1], 1.0, 0.5 * np.pi)
        Rb[:, :3, 3] = 0.0
        R = R @ Rb
    basal = section_transforms(0.0, hinges, 0.0)
    upper = section_transforms(0.0, lengths - hinges, 0.0)
    out = np.empty((2 * n + 1, 4, 4))
    out[0] = F = base
    for m in range(n):
        Hm = F @ basal[m] @ R[m]
        F = Hm @ upper[m]
        out[2 * m + 1], out[2 * m + 2] = Hm, F
    return out


@pytest.mark.parametrize("H", [1, 2])
def test_chain_frames_match_the_section_product(H: int) -> None:
    rng = np.random.default_rng(7)
    n = 22
    lengths = rng.uniform(0.01, 0.05, n)
    hinges = lengths * rng.uniform(0.2, 0.8, n)
    chain = ModuleChain(lengths, hinges, np.full(n, 5e-3), H)
    base = np.eye(4)
    base[:3, :3] = Rotation.random(random_state=3).as_matrix()
    base[:3, 3] = [0.1, -0.2, 0.3]
    theta = rng.uniform(-0.6, 0.6, (n, H))
    F = chain.frames(base, theta)
    ref = _reference_frames(base, theta, lengths, hinges)
    assert np.max(np.abs(F - ref)) < 1e-15
    # from module 7 on, the frames before it untouched
    theta2 = theta.copy()
    theta2[7:] += 0.1
    G = chain.frames_from(F.copy(), 7, theta2)
    assert np.array_equal(G[:15], F[:15])
    assert np.max(np.abs(G - _reference_frames(base, theta2, lengths, hinges))) < 1e-15
    # rigid: orthonormal rotations, the last row (0, 0, 0, 1)
    Rs = G[:, :3, :3]
    assert np.max(np.abs(Rs @ Rs.transpose(0, 2, 1) - np.eye(3))) < 1e-14
    assert np.array_equal(G[:, 3], np.tile([0.0, 0.0, 0.0, 1.0], (2 * n + 1, 1)))
