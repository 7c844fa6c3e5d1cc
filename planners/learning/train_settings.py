"""The voxel CNN's training settings, apart from the network (no torch import: the command
line shows their defaults without loading torch)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class TrainSettings:
    """Adam and the augmentation (units: voxels, quarter turns)."""

    epochs: int = 60
    batch_size: int = 16
    learning_rate: float = 1e-3
    weight_decay: float = 1e-4
    max_shift_voxels: int = 2
    seed: int = 0
