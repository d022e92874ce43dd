"""The tables of a scene as Python objects: `scene.camera.eye`,
`scene.lights[0].intensity`, `scene.materials["red"].ks`, every name as in
the scene format (docs/scene-format.md). Each change is checked at once by
the engine's parser and undone when refused."""

from __future__ import annotations

import numpy as np

__all__ = ["Table", "TableList", "TableMap", "plain"]


def plain(value):
    """A value as the scene format holds it: numpy arrays and scalars, and
    tuples, become lists and Python numbers."""
    if isinstance(value, Table):
        return {k: plain(v) for k, v in value._d.items()}
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    return value


def _frozen(value):
    """What reading a key gives: lists as tuples, so a read value cannot be
    changed behind the scene's back (assign it instead)."""
    if isinstance(value, list):
        return tuple(_frozen(v) for v in value)
    return value


class Table:
    """One table of a scene (`[camera]`, a light, a material, an object ...):
    its keys as attributes and items, with the scene format's names."""

    __slots__ = ("_d", "_owner")

    def __init__(self, d: dict, owner):
        object.__setattr__(self, "_d", d)
        object.__setattr__(self, "_owner", owner)

    def __getattr__(self, key: str):
        if key.startswith("_"):
            raise AttributeError(key)
        try:
            return self[key]
        except KeyError:
            raise AttributeError(f"no key `{key}`; the keys are {', '.join(self.keys())}") from None

    def __setattr__(self, key: str, value) -> None:
        self[key] = value

    def __getitem__(self, key: str):
        value = self._d[key]
        if isinstance(value, dict):
            return Table(value, self._owner)
        return _frozen(value)

    def __setitem__(self, key: str, value) -> None:
        self._owner._edit(self._d, key, plain(value))

    def __contains__(self, key: str) -> bool:
        return key in self._d

    def keys(self) -> list[str]:
        """The keys of this table (every key, defaults included)."""
        return [k for k in self._d if not k.startswith("__")]

    def to_dict(self) -> dict:
        """A copy as a plain dict."""
        return {k: plain(self._d[k]) for k in self.keys()}

    def __dir__(self):
        return self.keys()

    def __eq__(self, other) -> bool:
        other = other.to_dict() if isinstance(other, Table) else other
        return self.to_dict() == other

    def __repr__(self) -> str:
        return repr(self.to_dict())


class TableList:
    """An array of tables (`lights`, `objects`, `sections`): index, iterate,
    `append`, `del`, or assign a whole table at an index."""

    __slots__ = ("_items", "_owner")

    def __init__(self, items: list, owner):
        self._items = items
        self._owner = owner

    def __len__(self) -> int:
        return len(self._items)

    def __getitem__(self, i: int) -> Table:
        return Table(self._items[i], self._owner)

    def __iter__(self):
        return (Table(d, self._owner) for d in self._items)

    def __setitem__(self, i: int, table) -> None:
        self._owner._edit(self._items, i, plain(table))

    def __delitem__(self, i: int) -> None:
        self._owner._remove(self._items, i)

    def append(self, table) -> None:
        """Adds a table (a dict, or a `Table` of another scene)."""
        self._owner._append(self._items, plain(table))

    def __repr__(self) -> str:
        return repr([Table(d, self._owner).to_dict() for d in self._items])


class TableMap:
    """The named tables of `[materials]`: `scene.materials["red"].ks = 0.5`,
    `scene.materials["new"] = {"color": [0, 0, 1]}`."""

    __slots__ = ("_d", "_owner")

    def __init__(self, d: dict, owner):
        self._d = d
        self._owner = owner

    def __getitem__(self, name: str) -> Table:
        return Table(self._d[name], self._owner)

    def __setitem__(self, name: str, table) -> None:
        self._owner._edit(self._d, name, plain(table))

    def __delitem__(self, name: str) -> None:
        self._owner._remove(self._d, name)

    def __contains__(self, name: str) -> bool:
        return name in self._d

    def __iter__(self):
        return iter(self._d)

    def __len__(self) -> int:
        return len(self._d)

    def keys(self):
        """The material names."""
        return self._d.keys()

    def items(self):
        """(name, Table) pairs."""
        return [(k, Table(v, self._owner)) for k, v in self._d.items()]

    def __repr__(self) -> str:
        return repr({k: Table(v, self._owner).to_dict() for k, v in self._d.items()})
