"""A tiny validator for the subset of JSON Schema (2020-12) that `model.schema.json` uses.

Supported keywords: `type` (a name or a list), `properties`, `required`, `additionalProperties`
(false only), `items`, `enum`, `const`, `oneOf`, `$ref` (local `#/$defs/...` only), `minItems`,
`maxItems`. Any other keyword fails loudly, so the schema cannot silently outgrow the validator.
"""
from __future__ import annotations

_KNOWN = {"$schema", "$id", "title", "description", "$defs", "type", "properties", "required",
          "additionalProperties", "items", "enum", "const", "oneOf", "$ref", "minItems", "maxItems"}

_TYPES = {
    "object": lambda v: isinstance(v, dict),
    "array": lambda v: isinstance(v, list),
    "string": lambda v: isinstance(v, str),
    "boolean": lambda v: isinstance(v, bool),
    "integer": lambda v: isinstance(v, int) and not isinstance(v, bool),
    "number": lambda v: isinstance(v, (int, float)) and not isinstance(v, bool),
    "null": lambda v: v is None,
}


def errors(value, schema: dict, root: dict | None = None, path: str = "$") -> list[str]:
    """Every violation of `schema` by `value`, as `path: message` strings (empty when valid)."""
    root = root if root is not None else schema
    unknown = set(schema) - _KNOWN
    if unknown:
        raise ValueError(f"{path}: unsupported schema keywords {sorted(unknown)}")
    if "$ref" in schema:
        ref = schema["$ref"]
        if not ref.startswith("#/$defs/"):
            raise ValueError(f"{path}: unsupported $ref {ref}")
        return errors(value, root["$defs"][ref[len("#/$defs/"):]], root, path)
    out: list[str] = []
    if "type" in schema:
        types = schema["type"] if isinstance(schema["type"], list) else [schema["type"]]
        if not any(_TYPES[t](value) for t in types):
            return [f"{path}: {type(value).__name__} is not {'/'.join(types)}"]
    if "const" in schema and value != schema["const"]:
        out.append(f"{path}: {value!r} is not {schema['const']!r}")
    if "enum" in schema and value not in schema["enum"]:
        out.append(f"{path}: {value!r} not in {schema['enum']}")
    if "oneOf" in schema:
        # Cheap discrimination first (type, and const/enum members such as "kind"): a full
        # validation of every alternative would be exponential in the nesting depth.
        candidates = [s for s in schema["oneOf"] if _may_match(value, s, root)]
        matching = [s for s in candidates if not errors(value, s, root, path)]
        if len(matching) != 1:
            detail = "" if matching or not candidates else "; ".join(
                min((errors(value, s, root, path) for s in candidates), key=len))
            out.append(f"{path}: matches {len(matching)} of the oneOf alternatives {detail}")
    if isinstance(value, dict):
        props = schema.get("properties", {})
        for key in schema.get("required", []):
            if key not in value:
                out.append(f"{path}: missing {key!r}")
        if schema.get("additionalProperties") is False:
            for key in value:
                if key not in props:
                    out.append(f"{path}: unexpected {key!r}")
        for key, sub in props.items():
            if key in value:
                out.extend(errors(value[key], sub, root, f"{path}.{key}"))
    if isinstance(value, list):
        if "minItems" in schema and len(value) < schema["minItems"]:
            out.append(f"{path}: fewer than {schema['minItems']} items")
        if "maxItems" in schema and len(value) > schema["maxItems"]:
            out.append(f"{path}: more than {schema['maxItems']} items")
        if "items" in schema:
            for i, item in enumerate(value):
                out.extend(errors(item, schema["items"], root, f"{path}[{i}]"))
    return out


def _may_match(value, schema: dict, root: dict) -> bool:
    """False when `value` obviously fails `schema`: wrong type or a wrong const/enum member."""
    while "$ref" in schema:
        schema = root["$defs"][schema["$ref"][len("#/$defs/"):]]
    if "type" in schema:
        types = schema["type"] if isinstance(schema["type"], list) else [schema["type"]]
        if not any(_TYPES[t](value) for t in types):
            return False
    if isinstance(value, dict):
        for key, sub in schema.get("properties", {}).items():
            if key in value:
                if "const" in sub and value[key] != sub["const"]:
                    return False
                if "enum" in sub and value[key] not in sub["enum"]:
                    return False
    return True
