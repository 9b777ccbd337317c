"""JSON Schemas of the input files, generated from the models that validate them."""

from __future__ import annotations

import json

from pydantic import BaseModel

from gaitlab.motion.schema import KeyframeFile
from gaitlab.phases.schema import PhaseFile
from runtime.robot.description import RobotDescription
from runtime.robot.description_v2 import RobotDescriptionV2
from runtime.soccer.field import FieldDescription
from runtime.soccer.vision import VisionConfig

SCHEMAS: dict[str, type[BaseModel]] = {
    "phase-file": PhaseFile,
    "keyframes": KeyframeFile,
    "robot": RobotDescription,
    "robot-v2": RobotDescriptionV2,
    "field": FieldDescription,
    "vision": VisionConfig,
}


def schema_text(name: str) -> str:
    """The JSON Schema of input kind `name` (a key of `SCHEMAS`), as stable, indented JSON."""
    schema = SCHEMAS[name].model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["$id"] = f"gaitlab/{name}.schema.json"
    return json.dumps(schema, indent=2, sort_keys=True, ensure_ascii=False) + "\n"
