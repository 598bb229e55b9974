"""Reading a scene file's arrays of tables (``[[view]]``, ``[[motif]]``): one place for their checks.

Every problem is a ValueError naming the file, the table's index and the key, with the closest
known key suggested for a typo.
"""

from __future__ import annotations

import difflib
from collections.abc import Collection, Iterator, Mapping
from typing import Any

__all__ = ["suggest", "keyframe_tables"]


def suggest(key: str, known: Collection[str]) -> str:
    """``"; did you mean 'x'? (known keys: …)"`` for an unknown ``key``."""
    close = difflib.get_close_matches(key, sorted(known), n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    return f"{hint} (known keys: {', '.join(sorted(known))})"


def keyframe_tables(data: Any, where: str, table: str, known: Collection[str], *,
                    at_least: str = "one") -> Iterator[tuple[int, str, Mapping[str, Any]]]:
    """``(index, "table[i]", item)`` for each table of ``data`` (one table or a list of them).

    Raises ValueError, naming ``where``, for something that is not tables, a table that is not a
    mapping, or a key not in ``known``. ``at_least`` words the minimum in the message.
    """
    if isinstance(data, Mapping):
        data = [data]
    if not isinstance(data, list) or not data:
        raise ValueError(f"{where}: {table} must be {at_least} or more [[{table}]] tables")
    for i, item in enumerate(data):
        name = f"{table}[{i}]"
        if not isinstance(item, Mapping):
            raise ValueError(f"{where}: {name} must be a table, got {item!r}")
        for key in item:
            if key not in known:
                raise ValueError(f"{where}: unknown key '{name}.{key}'{suggest(key, known)}")
        yield i, name, item
