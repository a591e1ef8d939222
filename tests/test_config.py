"""Config validation: messages name the key and what is allowed; defaults are filled in."""

from dataclasses import dataclass

import pytest
from workflow_helpers import REPO

from tangle.config import ConfigError, parameters_from, validate_config, validate_section

SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "properties": {
        "rate": {"type": "number", "exclusiveMinimum": 0, "maximum": 10, "default": 1.0},
        "mode": {"enum": ["push", "tunnel"], "default": "push"},
        "grid": {"type": "object", "additionalProperties": False, "default": {},
                 "properties": {"cells": {"type": "integer", "minimum": 8, "default": 64}}},
    },
}


def test_defaults_are_filled_recursively():
    data = validate_section({}, SCHEMA, "mf")
    assert data == {"rate": 1.0, "mode": "push", "grid": {"cells": 64}}


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"rate": 0}, "mf.rate: 0 is out of range; allowed range (0, 10]"),
        ({"rate": 11}, "mf.rate: 11 is out of range; allowed range (0, 10]"),
        ({"mode": "pull"}, "mf.mode: 'pull' is not allowed; allowed values: ['push', 'tunnel']"),
        ({"grid": {"cels": 9}}, "mf.grid: unknown key 'cels' (did you mean 'cells'?); allowed keys: cells"),
        ({"grid": {"cells": 4}}, "mf.grid.cells: 4 is out of range; allowed range [8, inf)"),
        ({"rate": "fast"}, "mf.rate: 'fast' has the wrong type; expected number"),
    ],
)
def test_errors_name_the_key_and_the_allowed_values(data, message):
    with pytest.raises(ConfigError) as err:
        validate_section(data, SCHEMA, "mf")
    assert message in str(err.value)


def test_all_problems_reported_at_once():
    with pytest.raises(ConfigError) as err:
        validate_section({"rate": -1, "mode": "x"}, SCHEMA, "mf")
    assert "mf.rate" in str(err.value) and "mf.mode" in str(err.value)


def test_shipped_configs_validate():
    import yaml

    for name in ("config.yaml", "smoke.yaml"):
        config = yaml.safe_load((REPO / "config" / name).read_text())
        validate_config(config, REPO / "workflow" / "schemas")
        assert config["seed"] >= 0


def test_smoke_overrides_only_keys_the_default_has():
    import yaml

    default = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    smoke = yaml.safe_load((REPO / "config" / "smoke.yaml").read_text())

    def keys(d, prefix=""):
        out = set()
        for k, v in d.items():
            out.add(prefix + k)
            if isinstance(v, dict):
                out |= keys(v, prefix + k + ".")
        return out

    assert keys(smoke) <= keys(default)


def test_config_readme_documents_every_key():
    import yaml

    default = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    readme = (REPO / "config" / "README.md").read_text()

    def leaves(d, prefix=""):
        for k, v in d.items():
            if isinstance(v, dict) and v:
                yield from leaves(v, prefix + k + ".")
            else:
                yield prefix + k

    missing = [k for k in leaves(default) if f"`{k}`" not in readme]
    assert missing == []


@dataclass(frozen=True)
class Params:
    rate: float
    cells: int = 8

    def __post_init__(self):
        if self.rate <= 0:
            raise ValueError(f"rate must be > 0, got {self.rate}")


def test_parameters_from_rejects_unknown_keys_and_bad_values():
    assert parameters_from(Params, {"rate": 2.0}) == Params(2.0, 8)
    with pytest.raises(ConfigError, match=r"mf: unknown key\(s\) \['cels'\]"):
        parameters_from(Params, {"rate": 1.0, "cels": 3}, "mf")
    with pytest.raises(ConfigError, match="rate must be > 0"):
        parameters_from(Params, {"rate": -1.0}, "mf")
