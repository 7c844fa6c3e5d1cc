"""Property-based fuzzing (hypothesis) of the three surfaces bad input reaches: config files,
every device RPC verb's argument decoding, and every ``cmd/*`` verb of the cell service. Each
input gets a clear answer — a model or a refusal with its reason — never a crash, and a refused
command never steps the world."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from scoopcell.app.config.loading import ConfigError, load_cell
from scoopcell.devices.rpc_schema import VERBS
from tests.conftest import CELL_FILE
from tests.supervision import in_process_cell, task_file

JSON = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(10**12), 10**12)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=20),
    lambda inner: st.lists(inner, max_size=5) | st.dictionaries(st.text(max_size=12), inner, max_size=5),
    max_leaves=20,
)
FIELDS = ("order", "sources", "resume", "override", "item", "count", "target", "per_grasp", "object", "plane")


def mangled(good: dict[str, Any], edits: list[tuple[str, str, Any]]) -> dict[str, Any]:
    """A copy of the config ``good`` with each edit applied: a top-level key dropped, set to a
    value, or its first nested key set to it."""
    data = json.loads(json.dumps(good))
    for key, how, value in edits:
        if how == "drop":
            data.pop(key, None)
        elif how == "set":
            data[key] = value
        elif isinstance(data.get(key), dict) and data[key]:
            data[key][sorted(data[key])[0]] = value
    return data


def payloads() -> st.SearchStrategy[bytes]:
    """Garbage bytes, any JSON, and objects with the commands' own field names and wrong values."""
    near = st.dictionaries(st.sampled_from(FIELDS), JSON, max_size=4)
    lines = st.fixed_dictionaries(
        {"order": st.lists(st.dictionaries(st.sampled_from(FIELDS), JSON, max_size=5), max_size=4)}
    )
    as_json = (JSON | near | lines).map(lambda v: json.dumps(v, allow_nan=True).encode())
    return st.binary(max_size=200) | as_json


def test_every_rpc_verbs_arguments_decode_or_are_refused_with_a_reason() -> None:
    verbs = [(kind, name, verb) for kind, table in VERBS.items() for name, verb in table.items()]

    @settings(max_examples=400, deadline=None, derandomize=True)
    @given(st.sampled_from(verbs), st.dictionaries(st.text(max_size=15), JSON, max_size=5) | JSON)
    def decode(pick: tuple[str, str, Any], args: Any) -> None:
        kind, name, verb = pick
        try:
            model = verb.args.model_validate(args)
        except ValidationError as e:
            assert e.errors() and e.errors()[0]["msg"], (kind, name, args)
            return
        for value in model.model_dump().values():  # what is accepted is finite
            for x in value if isinstance(value, list) else [value]:
                for y in x if isinstance(x, list) else [x]:
                    assert not (isinstance(y, float) and not math.isfinite(y)), (kind, name, args)

    decode()


def test_a_mangled_cell_file_loads_or_is_refused_naming_the_file(tmp_path: Path) -> None:
    good = yaml.safe_load(CELL_FILE.read_text())
    keys = sorted(good)

    @settings(
        max_examples=200,
        deadline=None,
        derandomize=True,
        suppress_health_check=[HealthCheck.function_scoped_fixture],
    )
    @given(
        st.lists(st.tuples(st.sampled_from(keys), st.sampled_from(["drop", "set", "nest"]), JSON), max_size=3)
    )
    def mangle(edits: list[tuple[str, str, Any]]) -> None:
        path = tmp_path / "cell.yaml"
        path.write_text(yaml.safe_dump(mangled(good, edits)))
        try:
            load_cell(path)
        except ConfigError as e:
            assert str(path) in str(e), str(e)

    mangle()


def test_every_cmd_verb_answers_garbage_with_a_reason_and_a_refusal_moves_nothing(tmp_path: Path) -> None:
    verbs = ("start", "pause", "resume", "abort", "estop", "status", "confirm", "reset", "bogus")
    task = task_file(
        tmp_path,
        {"bin_table": {"item": "meatball", "count": 1}},
        [{"item": "meatball", "count": 1, "target": "plate"}],
    )
    with in_process_cell(task) as c:

        @settings(max_examples=300, deadline=None, derandomize=True)
        @given(st.sampled_from(verbs), payloads())
        def command(verb: str, raw: bytes) -> None:
            t0 = c.sim.world.time_s
            # a refusal must not move anything; the cell may be moving on its own (homing after an
            # accepted reset, an accepted order), and then the world steps whatever we send
            busy = c.service.controller.state_name not in ("idle", "done", "estopped", "fault", "paused")
            reply = c.service.handle(verb, raw)
            assert isinstance(reply["ok"], bool) and isinstance(reply["state"], dict)
            if not reply["ok"]:
                assert isinstance(reply["error"], str) and len(reply["error"]) > 8, (verb, raw[:60])
                if not busy:
                    assert c.sim.world.time_s == t0, (verb, raw[:60], reply["error"])  # nothing moved

        command()
