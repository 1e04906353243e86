#!/usr/bin/python3
"""Checks the API's answers against its OpenAPI 3.1 document (api/openapi.json).

    validate_api_log.py --document api/openapi.json --check-document
        the document itself: OpenAPI 3.1, paths with operations, each with responses, every
        response and parameter reference resolving, every schema valid JSON Schema 2020-12.
    validate_api_log.py --document api/openapi.json LOG_OR_DIR...
        every exchange the system tests logged (tests/system/plansd_process.hpp, log_exchange:
        JSON lines {"method", "path", "status", "content_type", "body"}): its path and method in
        the document, its status documented for them, its content type one the response
        documents, and a JSON body valid against the response's schema.

An answer the document need not list: 404 for a path it does not have, 405 for a method a path
does not take, 401/403 from the token check that comes before both; each must still be the
{"error"} document. Exit status 1 with one line per problem, naming the request.
Debian's python3-jsonschema (Draft202012Validator); $refs resolve inside the document.
"""
import argparse
import json
import os
import sys
from urllib.parse import urlsplit

from jsonschema import Draft202012Validator

METHODS = ("get", "put", "post", "delete", "patch", "head", "options", "trace")
GENERIC_ERRORS = {401, 403, 404, 405}


def pointer(*parts):
    return "#/" + "/".join(str(p).replace("~", "~0").replace("/", "~1") for p in parts)


def carries_error(doc, schema):
    """An error answer is the Error document, or a named document that requires its string `error`
    (a calibration drive's 422 adds the fit's diagnostics)."""
    if schema == {"$ref": "#/components/schemas/Error"}:
        return True
    if not isinstance(schema, dict) or set(schema) != {"$ref"}:
        return False
    try:
        target = resolve(doc, schema)
    except KeyError:
        return False
    return ("error" in target.get("required", [])
            and target.get("properties", {}).get("error", {}).get("type") == "string")


def resolve(doc, node):
    """Follows a local $ref (#/...) to what it names; raises KeyError for one that does not resolve."""
    seen = 0
    while isinstance(node, dict) and "$ref" in node:
        ref = node["$ref"]
        if not ref.startswith("#/"):
            raise KeyError(f"$ref {ref} is not inside the document")
        node = doc
        for part in ref[2:].split("/"):
            node = node[part.replace("~1", "/").replace("~0", "~")]
        seen += 1
        if seen > 20:
            raise KeyError(f"$ref loop at {ref}")
    return node


class Document:
    def __init__(self, doc):
        self.doc = doc
        self.validators = {}

    def validator(self, where):
        """A validator of the schema at JSON pointer `where`, with the document as its root, so that
        its "#/components/schemas/..." references resolve (the document's other keys are unknown
        keywords to JSON Schema and ignored)."""
        if where not in self.validators:
            root = dict(self.doc)
            root["$ref"] = where
            self.validators[where] = Draft202012Validator(root)
        return self.validators[where]

    def match(self, path):
        """The document's path template for a concrete path ({id} matching one non-empty segment)."""
        if path in self.doc["paths"]:
            return path
        want = path.split("/")
        for template in self.doc["paths"]:
            have = template.split("/")
            if len(have) != len(want):
                continue
            if all((h.startswith("{") and h.endswith("}") and w) or h == w for h, w in zip(have, want)):
                return template
        return None


def check_document(doc):
    problems = []
    if not str(doc.get("openapi", "")).startswith("3.1."):
        problems.append(f"openapi is {doc.get('openapi')!r}, not 3.1.x")
    missing = [key for key in ("info", "paths") if not isinstance(doc.get(key), dict) or not doc[key]]
    if missing:
        return problems + [f"no {key}" for key in missing]
    for key in ("title", "version"):
        if key not in doc["info"]:
            problems.append(f"info has no {key}")
    schemes = doc.get("components", {}).get("securitySchemes", {})
    for path, item in doc["paths"].items():
        if not path.startswith("/"):
            problems.append(f"path {path} does not start with /")
        operations = [m for m in item if m in METHODS]
        if not operations:
            problems.append(f"{path}: no operation")
        for p in item.get("parameters", []):
            try:
                resolve(doc, p)
            except KeyError as e:
                problems.append(f"{path}: parameter: {e}")
        for m in operations:
            op = item[m]
            where = f"{m.upper()} {path}"
            responses = op.get("responses")
            if not isinstance(responses, dict) or not responses:
                problems.append(f"{where}: no responses")
                continue
            for p in op.get("parameters", []):
                try:
                    resolve(doc, p)
                except KeyError as e:
                    problems.append(f"{where}: parameter: {e}")
            for req in op.get("security", doc.get("security", [])):
                for name in req:
                    if name not in schemes:
                        problems.append(f"{where}: security scheme {name} is not in components.securitySchemes")
            for status, response in responses.items():
                if not (status.isdigit() and 100 <= int(status) <= 599) and status != "default":
                    problems.append(f"{where}: response {status} is not a status code")
                try:
                    response = resolve(doc, response)
                except KeyError as e:
                    problems.append(f"{where} {status}: {e}")
                    continue
                if "description" not in response:
                    problems.append(f"{where} {status}: no description")
                if status.isdigit() and int(status) >= 400:
                    schema = response.get("content", {}).get("application/json", {}).get("schema")
                    if not carries_error(doc, schema):
                        problems.append(f"{where} {status}: an error answer that is not the Error document "
                                        "(or a document that requires its string `error`)")
    for name, schema in doc.get("components", {}).get("schemas", {}).items():
        try:
            Draft202012Validator.check_schema(schema)
        except Exception as e:  # jsonschema.SchemaError
            problems.append(f"components.schemas.{name}: {e}")
    # Every $ref anywhere resolves.
    def walk(node, where):
        if isinstance(node, dict):
            if "$ref" in node:
                try:
                    resolve(doc, {"$ref": node["$ref"]})
                except KeyError as e:
                    problems.append(f"{where}: {e}")
            for k, v in node.items():
                walk(v, f"{where}/{k}")
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, f"{where}/{i}")
    walk(doc, "#")
    return problems


def media_type(content_type):
    return content_type.split(";")[0].strip().lower()


def is_json(media):
    return media == "application/json" or media.endswith("+json")


def check_body(document, where, media, body, schema_pointer):
    try:
        value = json.loads(body)
    except ValueError as e:
        return [f"{where}: the body is not JSON ({e})"]
    errors = sorted(document.validator(schema_pointer).iter_errors(value), key=lambda e: list(e.absolute_path))
    return [f"{where}: body at /{'/'.join(str(p) for p in e.absolute_path)}: {e.message}" for e in errors[:5]]


def check_exchange(document, ex):
    """The problems of one logged exchange (an empty list when it is what the document says)."""
    method = ex["method"].upper()
    target = ex["path"]
    status = int(ex["status"])
    where = f"{method} {target} -> {status}"
    path = urlsplit(target).path
    media = media_type(ex.get("content_type", ""))
    body = ex.get("body", "")
    doc = document.doc
    template = document.match(path)
    op_method = "get" if method == "HEAD" else method.lower()
    item = doc["paths"].get(template) if template else None
    if item is None or op_method not in item:
        if status not in GENERIC_ERRORS:
            what = "the path is not in the document" if item is None else f"{method} is not documented for {template}"
            return [f"{where}: {what}"]
        if method == "HEAD":
            return []
        return check_body(document, where, media, body, pointer("components", "schemas", "Error"))
    responses = item[op_method]["responses"]
    key = str(status) if str(status) in responses else "default" if "default" in responses else None
    if key is None:
        return [f"{where}: status {status} is not documented for {method} {template} (documented: {', '.join(responses)})"]
    response = resolve(doc, responses[key])
    content = response.get("content", {})
    if method == "HEAD" or not content:
        return [] if method == "HEAD" or not body else [f"{where}: a body where the document has none"]
    if media not in content:
        return [f"{where}: content type {ex.get('content_type')!r} is not the documented {', '.join(content)}"]
    if not is_json(media):
        return []
    if "$ref" in responses[key]:
        base = responses[key]["$ref"][2:].split("/")
        base = [p.replace("~1", "/").replace("~0", "~") for p in base]
    else:
        base = ["paths", template, op_method, "responses", key]
    return check_body(document, where, media, body, pointer(*base, "content", media, "schema"))


def log_files(args):
    for a in args:
        if os.path.isdir(a):
            for name in sorted(os.listdir(a)):
                if name.endswith(".jsonl"):
                    yield os.path.join(a, name)
        elif os.path.exists(a):
            yield a


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--document", required=True)
    parser.add_argument("--check-document", action="store_true")
    parser.add_argument("logs", nargs="*", help="JSON-lines files, or folders of *.jsonl")
    args = parser.parse_args(argv)
    with open(args.document, encoding="utf-8") as f:
        doc = json.load(f)
    problems = check_document(doc)
    for p in problems:
        print(f"{args.document}: {p}")
    if problems or args.check_document:
        if not problems:
            print(f"{args.document}: OpenAPI {doc['openapi']}, {len(doc['paths'])} paths: ok")
        return 1 if problems else 0
    document = Document(doc)
    count = 0
    bad = 0
    for file in log_files(args.logs):
        with open(file, encoding="utf-8") as f:
            for number, line in enumerate(f, 1):
                if not line.strip():
                    continue
                count += 1
                for p in check_exchange(document, json.loads(line)):
                    bad += 1
                    print(f"{os.path.basename(file)}:{number}: {p}")
    print(f"{count} answers checked against {args.document}: {bad} problems")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
