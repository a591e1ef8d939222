"""Workflow configuration: validation against JSON schemas (with defaults) and typed parameters.

The workflow's config is one mapping with a few top-level keys (``seed``, ...) and one section per
area (``meanfield``, ``engine``, ``trees``, ``sem``); each section has its own JSON schema,
``workflow/schemas/<section>.schema.yaml``. :func:`validate_config` checks everything before any job
runs, fills in defaults, and raises :class:`ConfigError` naming the offending key (as a dotted path),
its value and what is allowed. Library code then builds frozen dataclasses from the sections with
:func:`parameters_from`, which rejects unknown keys the same way.
"""

from __future__ import annotations

import dataclasses
import difflib
from collections.abc import Mapping
from pathlib import Path
from typing import Any, TypeVar

import jsonschema
import yaml

T = TypeVar("T")


class ConfigError(ValueError):
    """A configuration value is missing, unknown, of the wrong type or out of range."""


def _path(error: jsonschema.ValidationError, prefix: str) -> str:
    parts = [prefix] if prefix else []
    parts += [str(p) for p in error.absolute_path]
    return ".".join(parts) or "<config>"


def _describe(error: jsonschema.ValidationError, prefix: str) -> str:
    where = _path(error, prefix)
    schema = error.schema if isinstance(error.schema, Mapping) else {}
    if error.validator == "additionalProperties":
        allowed = sorted(schema.get("properties", {}))
        extra = [k for k in error.instance if k not in schema.get("properties", {})]
        hints = []
        for key in extra:
            close = difflib.get_close_matches(key, allowed, n=1)
            hints.append(f"'{key}'" + (f" (did you mean '{close[0]}'?)" if close else ""))
        return f"{where}: unknown key {', '.join(hints)}; allowed keys: {', '.join(allowed)}"
    if error.validator == "enum":
        return f"{where}: {error.instance!r} is not allowed; allowed values: {error.validator_value}"
    if error.validator in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        lo = schema.get("minimum", schema.get("exclusiveMinimum", "-inf"))
        hi = schema.get("maximum", schema.get("exclusiveMaximum", "inf"))
        lo_b = "[" if "minimum" in schema else "("
        hi_b = "]" if "maximum" in schema else ")"
        return f"{where}: {error.instance!r} is out of range; allowed range {lo_b}{lo}, {hi}{hi_b}"
    if error.validator == "type":
        return f"{where}: {error.instance!r} has the wrong type; expected {error.validator_value}"
    if error.validator == "required":
        return f"{where}: {error.message}"
    desc = schema.get("description", "")
    return f"{where}: {error.message}" + (f" ({desc})" if desc else "")


def _with_defaults(validator_class):
    """A validator class that fills in ``default`` values of object properties while validating."""
    validate_properties = validator_class.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for name, sub in properties.items():
                if "default" in sub and name not in instance:
                    instance[name] = _copy(sub["default"])
        yield from validate_properties(validator, properties, instance, schema)

    return jsonschema.validators.extend(validator_class, {"properties": set_defaults})


def _copy(value):
    return yaml.safe_load(yaml.safe_dump(value))


_Validator = _with_defaults(jsonschema.Draft202012Validator)


def load_schema(path: str | Path) -> dict:
    with open(path) as fh:
        return yaml.safe_load(fh)


def validate_section(data: dict, schema: dict, prefix: str = "") -> dict:
    """Validate ``data`` in place against ``schema``, filling defaults; raise :class:`ConfigError`
    listing every problem, each with its dotted key."""
    errors = sorted(_Validator(schema).iter_errors(data), key=lambda e: list(e.absolute_path))
    if errors:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(_describe(e, prefix) for e in errors))
    return data


def validate_config(config: dict, schema_dir: str | Path) -> dict:
    """Validate the whole workflow config in place: the top-level schema ``config.schema.yaml`` and
    each section against ``<section>.schema.yaml`` in ``schema_dir``."""
    schema_dir = Path(schema_dir)
    sections = sorted(p.name.removesuffix(".schema.yaml") for p in schema_dir.glob("*.schema.yaml"))
    sections.remove("config")
    top = load_schema(schema_dir / "config.schema.yaml")
    top = {**top, "properties": {**top.get("properties", {}),
                                 **{s: {"type": "object", "default": {}} for s in sections}}}
    validate_section(config, top)
    for section in sections:
        validate_section(config[section], load_schema(schema_dir / f"{section}.schema.yaml"), section)
    return config


def parameters_from(cls: type[T], mapping: Mapping[str, Any], section: str = "", **overrides) -> T:
    """Build the frozen dataclass ``cls`` from a config mapping, rejecting keys it does not have."""
    fields = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(mapping) - fields)
    if unknown:
        raise ConfigError(
            f"{section or cls.__name__}: unknown key(s) {unknown}; allowed keys: {sorted(fields)}"
        )
    values = {**mapping, **overrides}
    try:
        return cls(**{k: _freeze(v) for k, v in values.items()})
    except (TypeError, ValueError) as err:
        raise ConfigError(f"{section or cls.__name__}: {err}") from err


def _freeze(value):
    if isinstance(value, list):
        return tuple(_freeze(v) for v in value)
    return value
