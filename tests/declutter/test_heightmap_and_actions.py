"""Heightmaps from the simulated camera and the action ↔ pixel ↔ world mappings (thesis ch. 5.2)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch
from hypothesis import given, settings
from hypothesis import strategies as st

from scoopcell.app.declutter.config import load_cell
from scoopcell.app.declutter.policy import heightmap_tensors
from scoopcell.app.declutter.session import DeclutterSession
from scoopcell.planners.declutter.actions import rotate_image, rotated_pixel
from scoopcell.planners.declutter.heightmap import WorkspaceSpec
from scoopcell.planners.declutter.q_network import DeclutterQNet
from scoopcell.planners.objects import BoxObject, build_object
from tests.conftest import ROOT


@pytest.fixture(scope="module")
def session():
    s = DeclutterSession(load_cell(ROOT / "config/cells/ssg_iiwa_declutter.yaml"), {}, seed=0)
    yield s
    s.close()


def test_a_box_lands_on_its_pixels_at_its_height(session: DeclutterSession) -> None:
    """A 6 × 4 × 5 cm box centred at (0.60, −0.05) and turned 30° covers the pixels of its
    footprint at 5 cm, and nothing else of the workspace rises."""
    box = build_object(BoxObject(name="b", shape="box", size_m=(0.06, 0.04, 0.05), mass_kg=0.2), ROOT)
    yaw = math.radians(30.0)
    q = np.array([0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)])
    session.sim.world.add_object(box, np.array([0.60, -0.05, 0.025]), q)
    session.sim.world.advance(0.3)
    hm = session.observe()
    ws = session.cell.workspace
    rows, cols = np.indices(hm.height_m.shape)
    x0, y0 = ws.origin_xy_m
    dx = x0 + (cols + 0.5) * ws.resolution_m - 0.60
    dy = y0 + (rows + 0.5) * ws.resolution_m + 0.05
    a = dx * math.cos(yaw) + dy * math.sin(yaw)
    b = -dx * math.sin(yaw) + dy * math.cos(yaw)
    inside = (np.abs(a) < 0.03 - 0.004) & (np.abs(b) < 0.02 - 0.004)
    outside = (np.abs(a) > 0.03 + 0.006) | (np.abs(b) > 0.02 + 0.006)
    assert np.median(hm.height_m[inside]) == pytest.approx(0.05, abs=0.004)
    assert np.mean(hm.height_m[inside] > 0.04) > 0.95
    assert np.max(hm.height_m[outside]) < 0.01
    # the box's colour is what the colour heightmap shows there
    assert np.allclose(hm.color[inside].mean(0) / 255.0, np.asarray(box.rgba[:3]), atol=0.2)
    for o in list(session.sim.world.objects):
        session.sim.world.remove_object(o)


@settings(max_examples=60, deadline=None)
@given(st.floats(0.401, 0.699), st.floats(-0.149, 0.149))
def test_world_pixel_world_round_trip(x: float, y: float) -> None:
    """A table point maps to a pixel whose centre is within half a pixel of it."""
    ws = WorkspaceSpec()
    r, c = ws.world_to_pixel(np.array([x, y]))
    p = ws.pixel_to_world(r, c)
    assert abs(p[0] - x) <= ws.resolution_m / 2 + 1e-12 and abs(p[1] - y) <= ws.resolution_m / 2 + 1e-12


def test_outside_the_workspace_is_refused() -> None:
    with pytest.raises(ValueError, match="outside the workspace"):
        WorkspaceSpec().world_to_pixel(np.array([0.9, 0.0]))


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 15), st.integers(-35, 35), st.integers(-35, 35))
def test_rotating_a_heightmap_moves_a_pixel_where_the_mapping_says(k: int, dr: int, dc: int) -> None:
    """A pixel turned with the heightmap by orientation k lands where ``rotated_pixel`` says,
    and the direction of yaw β ends along +col (the primitive's frame)."""
    yaw = k * 2 * math.pi / 16
    img = np.zeros((101, 101), np.float32)
    img[49 + dr : 52 + dr, 49 + dc : 52 + dc] = (
        1.0  # a 3-pixel blob (a nearest-pixel turn can drop a single pixel)
    )
    out = rotate_image(img, yaw)
    r, c = rotated_pixel(50 + dr, 50 + dc, img.shape, yaw)
    if 0 <= round(r) < 101 and 0 <= round(c) < 101:
        assert out[round(r), round(c)] == 1.0
    r2, c2 = rotated_pixel(round(50 + 20 * math.sin(yaw)), round(50 + 20 * math.cos(yaw)), img.shape, yaw)
    assert abs(r2 - 50) < 1.0 and c2 > 69


def test_the_network_maps_are_in_the_heightmap_frame_at_every_orientation(session: DeclutterSession) -> None:
    """With each FCN replaced by 'Q = the depth channel', the Q map of every orientation,
    turned in and back by the network, is the heightmap itself: pixel (r, c) of any
    orientation's map is the action at heightmap pixel (r, c)."""
    box = build_object(BoxObject(name="b", shape="box", size_m=(0.05, 0.03, 0.04), mass_kg=0.1), ROOT)
    session.sim.world.add_object(box, np.array([0.62, 0.07, 0.02]), np.array([0, 0, 0, 1.0]))
    session.sim.world.advance(0.3)
    hm = session.observe()
    net = DeclutterQNet(("grasp",))

    class DepthIsQ(torch.nn.Module):
        def forward(self, color: torch.Tensor, ddd: torch.Tensor) -> torch.Tensor:
            return ddd[:, 0] * 0.1  # back to metres

    net.fcns["grasp"] = DepthIsQ()
    with torch.no_grad():
        maps = net.q_maps(*heightmap_tensors(net, hm))["grasp"].numpy()
    occupied = hm.height_m > 0.03
    for k in range(16):
        m = maps[k]
        assert np.mean(m[occupied] > 0.02) > 0.9, k
        assert np.mean(m[~occupied] > 0.02) < 0.01, k
    for o in list(session.sim.world.objects):
        session.sim.world.remove_object(o)
