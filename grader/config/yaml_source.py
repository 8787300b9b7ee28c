"""Reading a YAML file into plain data, with line numbers kept for error messages.

PyYAML silently keeps the last of two equal keys; a typo'd duplicate in a rubric then
changes points without anyone noticing, so duplicates are errors here. Syntax errors
are reported with the file and line. Line numbers of every mapping key are kept so that
a schema error can point at the line of the offending key.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from grader.config.errors import ConfigError


class _LineLoader(yaml.SafeLoader):
    """SafeLoader that records the line of each mapping key and refuses duplicate keys."""


def _construct_mapping(loader: _LineLoader, node: yaml.MappingNode, deep: bool = False) -> dict:
    loader.flatten_mapping(node)
    out: dict[Any, Any] = {}
    lines: dict[Any, int] = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        if key in out:
            raise ConfigError(
                loader.name,
                f"duplicate key '{key}' (first at line {lines[key]})",
                line=key_node.start_mark.line + 1,
            )
        out[key] = loader.construct_object(value_node, deep=True)
        lines[key] = key_node.start_mark.line + 1
    loader.key_lines[id(out)] = lines
    return out


_LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


class YamlDocument:
    """Parsed data of one YAML file plus a lookup from key paths to line numbers."""

    def __init__(self, path: Path, data: Any, key_lines: dict[int, dict[Any, int]]):
        self.path = path
        self.data = data
        self._key_lines = key_lines

    def line_of(self, key_path: list[Any]) -> int | None:
        """Line of the deepest key of ``key_path`` that exists (None if unknown)."""
        node = self.data
        line = None
        for key in key_path:
            if isinstance(node, dict) and key in node:
                line = self._key_lines.get(id(node), {}).get(key, line)
                node = node[key]
            elif isinstance(node, list) and isinstance(key, int) and 0 <= key < len(node):
                node = node[key]
            else:
                break
        return line


def read_yaml(path: str | Path) -> YamlDocument:
    """Parse ``path``; :class:`ConfigError` on unreadable files, syntax errors, duplicates."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(p, f"cannot read the file ({exc.strerror or exc})") from None
    except UnicodeDecodeError:
        raise ConfigError(p, "the file is not UTF-8 text") from None
    loader = _LineLoader(text)
    loader.name = str(p)
    loader.key_lines = {}
    try:
        data = loader.get_single_data()
    except ConfigError:
        raise
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        problem = exc.problem or "invalid YAML"
        raise ConfigError(p, f"YAML syntax error: {problem}", line=line) from None
    except yaml.YAMLError as exc:
        raise ConfigError(p, f"YAML syntax error: {exc}") from None
    finally:
        loader.dispose()
    return YamlDocument(p, data, loader.key_lines)
