"""JSON Schemas of ``assignment.yaml`` and scenario files, and readable errors from them.

Why jsonschema rather than hand-written checks: one declarative place says what every
key may hold (type, range, allowed keys), the same schema can be published for
instructors' editors, and the validator reports *every* problem with its key path, which
we turn into "file, line, key: what was expected". ``additionalProperties: false``
everywhere makes unknown (usually misspelt) keys errors instead of silently ignored.
"""

from __future__ import annotations

from typing import Any

import jsonschema

from grader.config.errors import ConfigError
from grader.config.model import VISIBILITIES
from grader.config.yaml_source import YamlDocument
from grader.tasks.registry import TASK_SPECS
from grader.world.gait_mode import HOLD_BODY_CHOICES

_NUMBER = {"type": "number"}
_POS = {"type": "number", "exclusiveMinimum": 0}
_NONNEG = {"type": "number", "minimum": 0}

#: A time signal: a constant, piecewise-constant steps or piecewise-linear points.
_POINTS = {
    "type": "array",
    "minItems": 1,
    "items": {"type": "array", "minItems": 2, "maxItems": 2, "items": _NUMBER},
}
SIGNAL = {
    "description": "a number, {steps: [[t, value], ...]} or {linear: [[t, value], ...]}",
    "anyOf": [
        _NUMBER,
        {
            "type": "object",
            "additionalProperties": False,
            "required": ["steps"],
            "properties": {"steps": _POINTS},
        },
        {
            "type": "object",
            "additionalProperties": False,
            "required": ["linear"],
            "properties": {"linear": _POINTS},
        },
    ],
}


def _task_schema(task_id: str) -> dict[str, Any]:
    spec = TASK_SPECS[task_id]
    props: dict[str, Any] = {
        "title": {"type": "string", "minLength": 1},
        "points": _NONNEG,
        "visibility": {"enum": list(VISIBILITIES)},
        "prerequisites": {"type": "array", "items": {"enum": list(TASK_SPECS)}},
        "weights": {
            "type": "object",
            "additionalProperties": False,
            "properties": {name: _NONNEG for name in spec.weights},
        },
        "tolerances": {
            "type": "object",
            "additionalProperties": False,
            "properties": {name: _NONNEG for name in spec.tolerances},
        },
    }
    props.update({name: option.schema for name, option in spec.options.items()})
    return {"type": "object", "additionalProperties": False, "properties": props}


ASSIGNMENT_SCHEMA: dict[str, Any] = {
    "type": "object",
    "additionalProperties": False,
    "required": ["constants", "tasks"],
    "properties": {
        "description": {"type": "string"},
        "constants": {
            "type": "object",
            "additionalProperties": False,
            "required": [
                "CONTROL_STEP",
                "FREQUENCY",
                "SWIM_AMPL",
                "WALK_AMPL",
                "L",
                "b",
                "WATER_LEVEL",
            ],
            "properties": {
                "CONTROL_STEP": {"type": "integer", "minimum": 1, "maximum": 1000},
                "FREQUENCY": _POS,
                "SWIM_AMPL": _NONNEG,
                "WALK_AMPL": _NONNEG,
                "L": _POS,
                "b": _NONNEG,
                "WATER_LEVEL": _NUMBER,
                "WALK_BODY_PROFILE": {
                    "type": "array",
                    "minItems": 6,
                    "maxItems": 6,
                    "items": _NUMBER,
                },
            },
        },
        "grading": {
            "type": "object",
            "additionalProperties": False,
            "properties": {
                "settle_s": _NONNEG,
                "whole_share": {"type": "number", "minimum": 0, "maximum": 1},
                "no_motion_rad": _NONNEG,
            },
        },
        "tasks": {
            "type": "object",
            "minProperties": 1,
            "additionalProperties": False,
            "properties": {tid: _task_schema(tid) for tid in TASK_SPECS},
        },
    },
}

_VEC3 = {"type": "array", "minItems": 3, "maxItems": 3, "items": _NUMBER}

SCENARIO_SCHEMA: dict[str, Any] = {
    "type": "object",
    "additionalProperties": False,
    "required": ["world", "duration_s", "feeds"],
    "properties": {
        "description": {"type": "string"},
        "world": {"type": "string", "minLength": 1},
        "duration_s": {"type": "number", "exclusiveMinimum": 0, "maximum": 600},
        "seed": {"type": "integer", "minimum": 0},
        "hold_body": {"enum": list(HOLD_BODY_CHOICES)},
        "start": {
            "type": "object",
            "additionalProperties": False,
            "required": ["position"],
            "properties": {"position": _VEC3, "yaw_deg": _NUMBER,
                           "pitch_deg": {"type": "number", "minimum": -90, "maximum": 90}},
        },
        "sensors": {
            "type": "object",
            "additionalProperties": False,
            "properties": {
                "gps": {
                    "type": "object",
                    "additionalProperties": False,
                    "required": ["z"],
                    "properties": {"x": SIGNAL, "y": SIGNAL, "z": SIGNAL},
                },
                "eyes": {
                    "type": "object",
                    "additionalProperties": False,
                    "required": ["left", "right"],
                    "properties": {"left": SIGNAL, "right": SIGNAL},
                },
            },
        },
        "reference_trace": {"type": "string", "minLength": 1},
        "feeds": {
            "type": "array",
            "minItems": 1,
            "uniqueItems": True,
            "items": {"enum": list(TASK_SPECS)},
        },
    },
}


def _describe(error: jsonschema.ValidationError) -> str:
    """One sentence saying what was expected, in an instructor's words."""
    v = error.validator
    if v == "additionalProperties":
        allowed = sorted(error.schema.get("properties", {}))
        extra = sorted(set(error.instance) - set(allowed))
        names = ", ".join(repr(k) for k in extra)
        return f"unknown key {names}; allowed keys are: {', '.join(allowed)}"
    if v == "required":
        return str(error.message).replace("is a required property", "is missing (required)")
    if v == "type":
        return f"expected {error.validator_value}, got {error.instance!r}"
    if v == "enum":
        options = ", ".join(map(str, error.validator_value))
        return f"expected one of {options}, got {error.instance!r}"
    if v == "anyOf" and "description" in error.schema:
        return f"expected {error.schema['description']}, got {error.instance!r}"
    if v in ("minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum"):
        word = {
            "minimum": ">=",
            "exclusiveMinimum": ">",
            "maximum": "<=",
            "exclusiveMaximum": "<",
        }[v]
        return f"expected a number {word} {error.validator_value}, got {error.instance!r}"
    if v in ("minItems", "maxItems"):
        return f"expected a list with {v[:3]} {error.validator_value} items, got {error.instance!r}"
    return str(error.message)


def validate(doc: YamlDocument, schema: dict[str, Any]) -> None:
    """Raise :class:`ConfigError` listing every schema violation of ``doc``."""
    if doc.data is None:
        raise ConfigError(doc.path, "the file is empty")
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(doc.data), key=lambda e: [str(p) for p in e.path])
    if not errors:
        return
    lines = []
    for err in errors:
        path = list(err.path)
        if err.validator == "additionalProperties" and isinstance(err.instance, dict):
            extra = sorted(set(err.instance) - set(err.schema.get("properties", {})), key=str)
            path = [*path, extra[0]] if extra else path
        key = ".".join(str(p) for p in path) or "(top level)"
        line = doc.line_of(path)
        where = f"line {line}, " if line else ""
        lines.append(f"{where}at '{key}': {_describe(err)}")
    raise ConfigError(doc.path, "; ".join(lines))
