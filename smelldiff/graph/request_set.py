"""The protocol-written grounding requests (conf/language/requests.yaml), the relational requests
over multi-leak scenes (conf/language/relations.yaml), and their fixed splits.

Each request has a ``query``, an expected ``gas`` (a catalogue gas, ``air`` for no gas, or ``none``
for something outside the catalogue, which must get no confident match) and a ``style``. The
split is a function of the text alone (:func:`split_of`), so adding a request never moves another.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from functools import lru_cache

from smelldiff.config_files import config_entry

NONE = "none"
SPLITS = ("development", "test")
DEV_BYTE_LIMIT = 103  # first SHA-1 byte below this: development (about 40 %)


@dataclass(frozen=True)
class Request:
    query: str
    gas: str
    style: str
    split: str


def split_of(query: str) -> str:
    """``development`` or ``test``, from the SHA-1 of the request text."""
    return SPLITS[0] if hashlib.sha1(query.encode("utf-8")).digest()[0] < DEV_BYTE_LIMIT else SPLITS[1]


@lru_cache(maxsize=1)
def all_requests() -> tuple[Request, ...]:
    rows = config_entry("language", "requests")["requests"]
    out = tuple(Request(r["query"], r["gas"], r["style"], split_of(r["query"])) for r in rows)
    if len({r.query for r in out}) != len(out):
        raise ValueError("conf/language/requests.yaml holds a request twice")
    return out


def requests(split: str) -> list[Request]:
    """The requests of one split (``development`` or ``test``)."""
    if split not in SPLITS:
        raise ValueError(f"split must be one of {SPLITS}, got {split!r}")
    return [r for r in all_requests() if r.split == split]


@dataclass(frozen=True)
class RelationalRequest:
    """A request over one scene of conf/language/relations.yaml; ``zone`` is the expected zone id
    ("gas/index") or ``none`` (no zone of the gas fits the place it names)."""

    scene: str
    query: str
    zone: str
    split: str


@lru_cache(maxsize=1)
def relational_set() -> tuple[dict, tuple[RelationalRequest, ...]]:
    """(scenes {name: {world, zones: [{gas, position, peak}]}}, every relational request)."""
    data = config_entry("language", "relations")
    scenes = data["scenes"]
    out = []
    for i, r in enumerate(data["requests"]):
        if r["scene"] not in scenes:
            raise ValueError(f"conf/language/relations.yaml requests[{i}]: unknown scene {r['scene']!r}")
        out.append(RelationalRequest(r["scene"], r["query"], r["zone"], split_of(f"{r['scene']}|{r['query']}")))
    if len({(r.scene, r.query) for r in out}) != len(out):
        raise ValueError("conf/language/relations.yaml holds a request twice")
    return scenes, tuple(out)


def relational_requests(split: str) -> list[RelationalRequest]:
    """The relational requests of one split (``development`` or ``test``)."""
    if split not in SPLITS:
        raise ValueError(f"split must be one of {SPLITS}, got {split!r}")
    return [r for r in relational_set()[1] if r.split == split]
