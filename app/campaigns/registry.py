"""The campaign of each system, by its ``kind:``: module paths imported when asked for (no
registration by import side effect, no default system)."""

from __future__ import annotations

import importlib

from scoopcell.app.campaigns.engine import Campaign
from scoopcell.app.config.kinds import SYSTEM_KINDS

CAMPAIGN_MODULES: dict[str, str] = {
    "tray": "scoopcell.app.tray.trials",
    "scoop_grasp": "scoopcell.app.scoop_grasp.trials",
    # Table 7.2 joins two systems (the scoop grasp runs, the topology design is mounted): the
    # composition root holds it
    "topology": "scoopcell.app.cli.topology_trials",
    # ch. 6's grasps join two systems too (the scoop grasp runs, the designed scoops are mounted)
    "scoop_design": "scoopcell.app.cli.scoop_design_trials",
    # ch. 4's grasps run on the scoop-grasp system's bench
    "primitives": "scoopcell.app.cli.primitives_trials",
}


def campaign_for(kind: str) -> Campaign:
    """The ``CAMPAIGN`` of the system ``kind`` (KeyError naming the known kinds)."""
    if kind not in CAMPAIGN_MODULES:
        raise KeyError(f"no campaigns for kind {kind!r} (known: {', '.join(CAMPAIGN_MODULES)})")
    campaign = importlib.import_module(CAMPAIGN_MODULES[kind]).CAMPAIGN
    assert isinstance(campaign, Campaign) and campaign.kind == kind
    return campaign


assert set(CAMPAIGN_MODULES) <= set(SYSTEM_KINDS)
