"""The fully convolutional Q-networks of thesis ch. 5.2.3 (after Zeng et al.'s VPG), with a
compact trunk trained from scratch.

Per primitive one FCN: a colour trunk (RGB heightmap) and a depth trunk (the height map as
three identical channels, DDD, normalised), channel concatenation, then two 1×1 convolutions
interleaved with spatial batch norm and ReLU, bilinear upsampling back to the input's size.
The heightmap is padded to its diagonal and turned by each of the 16 orientations before the
trunks (so the primitive always acts along the image's +x in the turned frame), and each
output map is turned back and cropped: one pixel-dense Q map per orientation, in the
heightmap's own frame.

Why not VPG's DenseNet-121 pair: no ImageNet weights can be downloaded here, a DenseNet
trained from scratch on a few thousand transitions overfits, and one decision (16 turns × 2
primitives) of a DenseNet-121 pair takes ~2.7 s on one core of this machine. The trunk here
is three 3×3 conv–BN–ReLU blocks, the first of stride 2, and a 2× max-pool (``compact``: a
receptive field of ~6 cm at 3 mm per pixel) — about 30 k parameters per primitive; ``wide``
adds a second 2× max-pool and two more blocks, the last dilated (a receptive field of ~22 cm,
~68 k parameters): the SSG's grasp puts its scoop's tip down on the free table up to 15 cm
behind the pixel and its fingers ahead of it, which a 6 cm view of the pixel cannot see.

Batch norm normalises with the statistics of the batch at hand, in training and in use alike
(no running averages): the learner updates on one orientation of one heightmap, the policy
evaluates 16 turned copies of the same heightmap, and both see the same per-channel
statistics, so the Q value learned at a pixel is the one the policy reads there."""

from __future__ import annotations

import math
from typing import Literal

import torch
from torch import nn
from torch.nn import functional

from scoopcell.planners.declutter.actions import N_ROTATIONS, PRIMITIVES

HEIGHT_SCALE_M = 0.1  # depth heightmaps are divided by this before the trunk


def padded_size(pixels: int, multiple: int = 4) -> int:
    """The side of the padded heightmap: at least its diagonal, a multiple of the trunk's stride."""
    d = math.ceil(pixels * math.sqrt(2.0))
    return int(math.ceil(d / multiple) * multiple)


def rotate_batch(x: torch.Tensor, yaw_rad: torch.Tensor) -> torch.Tensor:
    """Each image ``x[b]`` (B, C, S, S) turned so that what lay along direction ``yaw[b]`` (in
    (col, row) coordinates) from the centre now lies along +col: the content turned by −yaw."""
    c, s = torch.cos(yaw_rad), torch.sin(yaw_rad)
    zero = torch.zeros_like(c)
    # output(p) = input(R(yaw) p) in normalised (x = col, y = row) coordinates
    theta = torch.stack([torch.stack([c, -s, zero], 1), torch.stack([s, c, zero], 1)], 1)
    grid = functional.affine_grid(theta, list(x.shape), align_corners=False)
    return functional.grid_sample(x, grid, mode="bilinear", padding_mode="zeros", align_corners=False)


def _block(c_in: int, c_out: int, dilation: int = 1) -> nn.Sequential:
    return nn.Sequential(
        nn.Conv2d(c_in, c_out, 3, padding=dilation, dilation=dilation, bias=False),
        nn.BatchNorm2d(c_out, track_running_stats=False),
        nn.ReLU(inplace=True),
    )


TrunkKind = Literal["compact", "wide"]


class Trunk(nn.Module):
    """``compact``: three 3×3 conv–BN–ReLU blocks, the first of stride 2, a 2× max-pool, two
    more (stride 4); ``wide``: then another 2× max-pool, a block and a block dilated by 2
    (stride 8)."""

    def __init__(self, c_in: int = 3, width: int = 32, kind: TrunkKind = "compact") -> None:
        super().__init__()
        layers: list[nn.Module] = [
            nn.Conv2d(c_in, width // 2, 3, stride=2, padding=1, bias=False),
            nn.BatchNorm2d(width // 2, track_running_stats=False),
            nn.ReLU(inplace=True),
            nn.MaxPool2d(2),
            _block(width // 2, width),
            _block(width, width),
        ]
        if kind == "wide":
            layers += [nn.MaxPool2d(2), _block(width, width), _block(width, width, dilation=2)]
        self.net = nn.Sequential(*layers)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Features (B, width, S/stride, S/stride) of images (B, c_in, S, S)."""
        out: torch.Tensor = self.net(x)
        return out


class PrimitiveFcn(nn.Module):
    """One primitive's FCN on turned, padded heightmaps: Q map (B, S, S) per input."""

    def __init__(self, width: int = 32, trunk: TrunkKind = "compact") -> None:
        super().__init__()
        self.color = Trunk(3, width, trunk)
        self.depth = Trunk(3, width, trunk)
        self.head = nn.Sequential(
            nn.BatchNorm2d(2 * width, track_running_stats=False),
            nn.ReLU(inplace=True),
            nn.Conv2d(2 * width, width, 1, bias=False),
            nn.BatchNorm2d(width, track_running_stats=False),
            nn.ReLU(inplace=True),
            nn.Conv2d(width, 1, 1),
        )

    def forward(self, color: torch.Tensor, ddd: torch.Tensor) -> torch.Tensor:
        """Q (B, S, S) of colour (B, 3, S, S) in [0, 1] and DDD depth (B, 3, S, S)."""
        f = torch.cat([self.color(color), self.depth(ddd)], 1)
        q = self.head(f)
        return functional.interpolate(q, size=color.shape[-2:], mode="bilinear", align_corners=False)[:, 0]


class DeclutterQNet(nn.Module):
    """The policy's Q-function: one ``PrimitiveFcn`` per primitive it has (``grasp`` alone, or
    ``push`` and ``grasp``), each evaluated on the heightmap turned to every orientation."""

    def __init__(
        self,
        primitives: tuple[str, ...] = PRIMITIVES,
        pixels: int = 100,
        width: int = 32,
        n_rotations: int = N_ROTATIONS,
        trunk: TrunkKind = "compact",
    ) -> None:
        super().__init__()
        unknown = set(primitives) - set(PRIMITIVES)
        if unknown or not primitives:
            raise ValueError(f"primitives must be among {PRIMITIVES}, got {primitives}")
        self.primitives = tuple(primitives)
        self.pixels, self.n_rotations = pixels, n_rotations
        self.trunk = trunk
        self.size = padded_size(pixels, 8 if trunk == "wide" else 4)
        self.fcns = nn.ModuleDict({p: PrimitiveFcn(width, trunk) for p in self.primitives})

    def prepare(self, color_u8: torch.Tensor, height_m: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Padded network inputs (1, 3, S, S) ×2 from one heightmap: colour (H, W, 3) uint8 and height (H, W) m."""
        pad = (self.size - self.pixels) // 2
        extra = self.size - self.pixels - pad
        color = color_u8.permute(2, 0, 1).float().div(255.0).unsqueeze(0)
        ddd = (height_m / HEIGHT_SCALE_M).unsqueeze(0).unsqueeze(0).repeat(1, 3, 1, 1)
        return functional.pad(color, (pad, extra, pad, extra)), functional.pad(ddd, (pad, extra, pad, extra))

    def q_maps(
        self,
        color: torch.Tensor,
        ddd: torch.Tensor,
        rotations: list[int] | None = None,
        primitive: str | None = None,
    ) -> dict[str, torch.Tensor]:
        """Q maps (R, H, W) in the heightmap's frame for each primitive (or only ``primitive``)
        at each orientation of ``rotations`` (default all), from one prepared input pair."""
        rots = list(range(self.n_rotations)) if rotations is None else rotations
        yaw = torch.tensor([r * 2.0 * math.pi / self.n_rotations for r in rots], dtype=torch.float32)
        c = rotate_batch(color.expand(len(rots), -1, -1, -1), yaw)
        d = rotate_batch(ddd.expand(len(rots), -1, -1, -1), yaw)
        pad = (self.size - self.pixels) // 2
        out = {}
        for name in self.primitives if primitive is None else (primitive,):
            q = self.fcns[name](c, d).unsqueeze(1)
            back = rotate_batch(q, -yaw)[:, 0]
            out[name] = back[:, pad : pad + self.pixels, pad : pad + self.pixels]
        return out
