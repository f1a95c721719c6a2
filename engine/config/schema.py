"""JSON Schemas generated from the pydantic models: one per config family, and world files."""

from __future__ import annotations

import json

from .scene import SceneConfig
from .tree import FAMILIES, ROOT_FILES


def json_schemas() -> dict[str, dict]:
    """Family name -> JSON Schema (draft 2020-12) for its YAML files."""
    from ..strategy.world import WORLD_ADAPTER  # world snapshots for `villa decide`
    from ..sweep.spec import SweepFile  # sweep files for `villa sweep`
    from ..sweep.tune import TuneFile  # tune files for `villa tune`
    from .profiles import ProfileFile

    out = {}
    for name, model in {**ROOT_FILES, **FAMILIES}.items():
        out[name] = model.model_json_schema(mode="validation")
    out["world"] = WORLD_ADAPTER.json_schema(mode="validation")
    out["scene"] = SceneConfig.model_json_schema(mode="validation")
    out["sweep"] = SweepFile.model_json_schema(mode="validation")
    out["tune"] = TuneFile.model_json_schema(mode="validation")
    out["profile"] = ProfileFile.model_json_schema(mode="validation")
    for schema in out.values():
        schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    return out


def schema_texts() -> dict[str, str]:
    """File name -> JSON text, e.g. 'formations.schema.json'."""
    return {
        f"{name}.schema.json": json.dumps(s, indent=2, sort_keys=True) + "\n"
        for name, s in json_schemas().items()
    }
