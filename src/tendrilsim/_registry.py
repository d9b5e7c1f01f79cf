"""One small registry type for every open set of tendrilsim (shapes, search modes, controllers,
coiling laws).

A registry maps a name (the word a scenario file uses) to an entry. Entries register themselves
where they are defined, so a new shape, mode or controller is one module plus one import line.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Generic, TypeVar

from tendrilsim.errors import InputError

__all__ = ["Registry"]

T = TypeVar("T")


class Registry(Generic[T]):
    """Names to entries, in registration order.

    Parameters
    ----------
    what : str
        What the entries are, for messages (``"support shape"``, ``"controller"``).

    Examples
    --------
    >>> modes = Registry[str]("search mode")
    >>> _ = modes.add("cone", "a cone about the base z axis")
    >>> modes["cone"]
    'a cone about the base z axis'
    >>> modes.names()
    ('cone',)
    """

    def __init__(self, what: str) -> None:
        self.what = what
        self._entries: dict[str, T] = {}

    def add(self, name: str, entry: T) -> T:
        """Register ``entry`` under ``name`` (a second entry with the same name is an error)."""
        if name in self._entries and self._entries[name] is not entry:
            raise ValueError(f"{self.what} {name!r} is registered already")
        self._entries[name] = entry
        return entry

    def register(self, name: str) -> Callable[[T], T]:
        """Decorator form of :meth:`add`."""

        def deco(entry: T) -> T:
            return self.add(name, entry)

        return deco

    def __getitem__(self, name: str) -> T:
        try:
            return self._entries[name]
        except KeyError:
            allowed = ", ".join(repr(n) for n in self._entries) or "none"
            raise InputError(f"unknown {self.what} {name!r}; allowed: {allowed}") from None

    def __contains__(self, name: object) -> bool:
        return name in self._entries

    def __iter__(self) -> Iterator[str]:
        return iter(self._entries)

    def __len__(self) -> int:
        return len(self._entries)

    def names(self) -> tuple[str, ...]:
        """The registered names, in registration order."""
        return tuple(self._entries)

    def items(self) -> list[tuple[str, T]]:
        """``(name, entry)`` pairs, in registration order."""
        return list(self._entries.items())
