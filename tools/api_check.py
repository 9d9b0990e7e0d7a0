#!/usr/bin/env python3
"""The JSON Schema files that api/openapi.yaml references stay in the part of draft-07 that
JSON Schema 2020-12 (OpenAPI 3.1) reads the same way.

The files are draft-07 (`$schema`), because the daemon's validator (valijson 1.0, Debian's
libvalijson-dev) knows drafts 3, 4 and 7 only, and the daemon advertises them to Foxglove as they
are. OpenAPI 3.1 allows a schema to declare its dialect with `$schema`, but the linter and the
client generator read every schema as 2020-12. That is sound as long as no keyword whose meaning
changed between the drafts is used:
- `$ref` with assertion siblings (draft-07 ignores siblings, 2020-12 applies them; annotations
  such as `description` are harmless);
- `items` as an array, `additionalItems` (2020-12: `prefixItems`, `items`);
- `dependencies` (2020-12: `dependentRequired` / `dependentSchemas`);
- 2019-09+ keywords draft-07 does not know (`$defs`, `prefixItems`, `unevaluated*`,
  `dependentRequired`, `dependentSchemas`, `$anchor`, `$dynamicRef`, `$recursiveRef`, ...).
`definitions` is kept: under 2020-12 it is an unknown keyword whose subschemas `$ref` still
reaches by JSON pointer. Exit 1 with the offending places listed.
"""
import json
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
API = ROOT / "api"
ANNOTATIONS = {"description", "title", "$comment", "examples", "default", "readOnly", "writeOnly", "deprecated"}
CHANGED = {"additionalItems", "dependencies"}
NEWER = {"$defs", "prefixItems", "unevaluatedItems", "unevaluatedProperties", "dependentRequired",
         "dependentSchemas", "$anchor", "$dynamicRef", "$dynamicAnchor", "$recursiveRef",
         "$recursiveAnchor", "$vocabulary", "minContains", "maxContains", "contentSchema"}
# Keywords whose values are maps of names to schemas (the names are not keywords).
NAME_MAPS = {"properties", "patternProperties", "definitions"}


def referenced_files():
    text = (API / "openapi.yaml").read_text()
    names = set(re.findall(r"['\"]?schemas/([A-Za-z0-9_.-]+\.json)", text))
    todo, seen = sorted(names), set()
    while todo:  # follow the files' own references to other files
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        doc = json.loads((API / "schemas" / name).read_text())
        for ref in re.findall(r'"\$ref":\s*"([^"#]+)', json.dumps(doc)):
            todo.append(ref)
    return sorted(seen)


def check(node, where, problems, in_name_map=False):
    if isinstance(node, list):
        for i, v in enumerate(node):
            check(v, f"{where}/{i}", problems)
        return
    if not isinstance(node, dict):
        return
    if in_name_map:
        for k, v in node.items():
            check(v, f"{where}/{k}", problems)
        return
    if "$ref" in node:
        extra = set(node) - {"$ref"} - ANNOTATIONS
        if extra:
            problems.append(f"{where}: $ref with {sorted(extra)} (draft-07 ignores them, 2020-12 applies them)")
    for k in sorted(set(node) & CHANGED):
        problems.append(f"{where}/{k}: its meaning differs between draft-07 and 2020-12")
    for k in sorted(set(node) & NEWER):
        problems.append(f"{where}/{k}: not a draft-07 keyword (valijson ignores it)")
    if isinstance(node.get("items"), list):
        problems.append(f"{where}/items: array form (2020-12: prefixItems)")
    for k, v in node.items():
        if k in ("enum", "const", "required", "examples", "default"):
            continue
        check(v, f"{where}/{k}", problems, in_name_map=k in NAME_MAPS)


def main():
    problems = []
    files = referenced_files()
    for name in files:
        doc = json.loads((API / "schemas" / name).read_text())
        if doc.get("$schema") != "http://json-schema.org/draft-07/schema#":
            problems.append(f"{name}: $schema is not draft-07")
        check(doc, name + "#", problems)
    for p in problems:
        print("api_check:", p, file=sys.stderr)
    if problems:
        return 1
    print(f"api_check: {len(files)} schema files referenced by api/openapi.yaml read the same as draft-07 and 2020-12")
    return 0


if __name__ == "__main__":
    sys.exit(main())
