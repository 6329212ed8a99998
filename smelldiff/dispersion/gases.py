"""The gas catalogue: one YAML per gas in ``conf/gas`` keyed by name."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from smelldiff.config_files import config_entry, config_names, entry_path

_KEYS = {"name", "display_name", "formula", "specific_gravity", "synonyms", "description", "cues"}


class UnknownGasError(KeyError):
    """A gas name that is not in the catalogue (the message lists the known ones)."""

    def __str__(self) -> str:
        return str(self.args[0])


@dataclass(frozen=True)
class Gas:
    """One species: ``specific_gravity`` relative to air (1 = neutral), names and description."""

    name: str
    display_name: str
    formula: str
    specific_gravity: float
    synonyms: tuple[str, ...]
    description: str
    cues: tuple[str, ...] = ()  # short phrases: places, equipment, processes, smell, alarms, slang


@lru_cache(maxsize=1)
def gas_catalogue() -> dict[str, Gas]:
    """Every committed gas, by name."""
    out = {}
    for name in config_names("gas"):
        path, data = entry_path("gas", name), config_entry("gas", name)
        unknown = set(data) - _KEYS
        missing = _KEYS - set(data)
        if unknown or missing:
            raise ValueError(f"{path}: unknown keys {sorted(unknown)}, missing keys {sorted(missing)}")
        if data["name"] != path.stem:
            raise ValueError(f"{path}: name {data['name']!r} does not match the file name")
        out[data["name"]] = Gas(data["name"], data["display_name"], str(data["formula"]),
                                float(data["specific_gravity"]), tuple(data["synonyms"]),
                                " ".join(str(data["description"]).split()), tuple(data["cues"]))
    return out


def get_gas(name: str) -> Gas:
    """The catalogue entry for ``name``; :class:`UnknownGasError` lists the known gases."""
    catalogue = gas_catalogue()
    if name not in catalogue:
        raise UnknownGasError(f"unknown gas {name!r}; known gases: {', '.join(sorted(catalogue))}")
    return catalogue[name]
