"""The 3D CNN of thesis ch. 4.2.2 and 6.2.5 (after Maturana and Scherer's VoxNet): a 32³
occupancy grid → conv 32@5³ (stride 2) → conv 32@3³ → max-pool 2³ → dense 128 → dense N. Ch. 6
ends in N sigmoids (each scoop's success, binary cross-entropy); ch. 4 in N logits (the shape
classes, cross-entropy). Training: Adam, seeded, the grids augmented by turns about z and
shifts of whole voxels; the learning curve is returned with the model."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch
from torch import nn

from scoopcell.planners.learning.train_settings import TrainSettings


class VoxelCnn(nn.Module):
    """The network (see the module doc); ``forward`` gives raw scores (B, N) for grids
    (B, n, n, n), or (B, C, n, n, n) with ``in_channels`` C > 1 (several grids of one scene)."""

    def __init__(self, n_outputs: int, grid: int = 32, in_channels: int = 1) -> None:
        super().__init__()
        self.in_channels = in_channels
        self.features = nn.Sequential(
            nn.Conv3d(in_channels, 32, kernel_size=5, stride=2),
            nn.LeakyReLU(0.1),
            nn.Conv3d(32, 32, kernel_size=3),
            nn.LeakyReLU(0.1),
            nn.MaxPool3d(2),
        )
        with torch.no_grad():
            flat = self.features(torch.zeros(1, in_channels, grid, grid, grid)).numel()
        self.head = nn.Sequential(
            nn.Flatten(), nn.Linear(flat, 128), nn.ReLU(), nn.Dropout(0.3), nn.Linear(128, n_outputs)
        )

    def forward(self, grids: torch.Tensor) -> torch.Tensor:
        """Raw scores (B, N) of occupancy grids (B, n, n, n) or (B, C, n, n, n)."""
        x = grids.unsqueeze(1) if grids.dim() == 4 else grids
        scores: torch.Tensor = self.head(self.features(x))
        return scores


@dataclass
class TrainResult:
    """The trained model and its learning curve (mean loss per epoch, train and held-out)."""

    model: VoxelCnn
    train_loss: list[float] = field(default_factory=list)
    val_loss: list[float] = field(default_factory=list)


def augment(grids: torch.Tensor, rng: np.random.Generator, max_shift: int) -> torch.Tensor:
    """Each grid shifted by up to ``max_shift`` voxels in x and y (a translated cloud) and
    mirrored across the wall's normal (y → −y: the same pair seen from the other side)."""
    out = grids.clone()
    for b in range(len(out)):
        sx, sy = (int(v) for v in rng.integers(-max_shift, max_shift + 1, 2))
        out[b] = torch.roll(out[b], shifts=(sx, sy), dims=(-3, -2))
        if rng.random() < 0.5:
            out[b] = torch.flip(out[b], dims=(-2,))
    return out


def train_voxel_cnn(
    grids: np.ndarray,
    targets: np.ndarray,
    loss: str = "bce",
    settings: TrainSettings | None = None,
    val_fraction: float = 0.2,
) -> TrainResult:
    """Fit a VoxelCnn to ``grids`` (M, n, n, n) or (M, C, n, n, n) and ``targets`` (M, N) in
    [0, 1] (``bce``) or class indices (M,) (``ce``); a seeded ``val_fraction`` is held out for
    the curve."""
    s = settings or TrainSettings()
    torch.manual_seed(s.seed)
    rng = np.random.default_rng(s.seed)
    X = torch.as_tensor(grids, dtype=torch.float32)
    Y = torch.as_tensor(targets, dtype=torch.float32 if loss == "bce" else torch.long)
    order = rng.permutation(len(X))
    n_val = round(val_fraction * len(X)) if len(X) >= 5 else 0
    val, train = order[:n_val], order[n_val:]
    n_out = Y.shape[1] if loss == "bce" else int(Y.max()) + 1
    model = VoxelCnn(n_out, grids.shape[-1], 1 if grids.ndim == 4 else grids.shape[1])
    criterion: nn.Module = nn.BCEWithLogitsLoss() if loss == "bce" else nn.CrossEntropyLoss()
    opt = torch.optim.Adam(model.parameters(), lr=s.learning_rate, weight_decay=s.weight_decay)
    result = TrainResult(model)
    for _ in range(s.epochs):
        model.train()
        perm = rng.permutation(train)
        total = 0.0
        for k in range(0, len(perm), s.batch_size):
            idx = perm[k : k + s.batch_size]
            xb = augment(X[idx], rng, s.max_shift_voxels)
            opt.zero_grad()
            batch_loss = criterion(model(xb), Y[idx])
            batch_loss.backward()
            opt.step()
            total += float(batch_loss.detach()) * len(idx)
        result.train_loss.append(total / max(len(train), 1))
        if n_val:
            model.eval()
            with torch.no_grad():
                result.val_loss.append(float(criterion(model(X[val]), Y[val])))
    model.eval()
    return result


def predict(model: VoxelCnn, grids: np.ndarray) -> np.ndarray:
    """Each output's probability (sigmoid) for grids (M, n, n, n): (M, N)."""
    model.eval()
    with torch.no_grad():
        return torch.sigmoid(model(torch.as_tensor(grids, dtype=torch.float32))).numpy()
