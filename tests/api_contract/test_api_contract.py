"""The API contract, checked with a real validator (jsonschema) against the real server.

- GET /api/openapi.json validates against the official OpenAPI 3.1 schema (with its dialect, so
  every Schema Object is checked), GET /api/asyncapi.json against the official AsyncAPI 2.6.0 one
  (both vendored in spec_schemas/, resolved offline);
- the schemas the documents embed are the repository's schema/ files (refs rewritten), so the
  documents and the UI's TypeScript types cannot drift;
- every operation of the OpenAPI document is called on a running actpermoma-server, on success
  and error paths; each answer's status must be documented for that operation and its body must
  validate against the schema given for that status and media type; every operation must have
  been exercised, with a success and an error;
- the messages of a real WebSocket session validate against the AsyncAPI document's messages.

Run by ctest (python_api_contract); by hand:
  /usr/bin/python3 tests/api_contract/test_api_contract.py --server build/apps/actpermoma-server \\
      --reachability-build build/robot/apm_reachability_build
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import unittest

from jsonschema import Draft7Validator, Draft202012Validator

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from contract_support import (DocumentSchemas, WebSocket, asyncapi_validator, errors_of,  # noqa: E402
                              http_request, load_json, openapi_validator)

SCHEMA_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "schema")
TOKEN = "contract-token"
AUTH = {"Authorization": f"Bearer {TOKEN}"}
OPTIONS = {}  # set by main(): server, reachability_build


class Server:
    """actpermoma-server on a free port with a token, a fresh database and a small reachability
    map (the episodes need one, not a good one)."""

    def __init__(self):
        self.dir = tempfile.mkdtemp(prefix="apm_api_contract_")
        reachability = os.path.join(self.dir, "reachability_tiago_dual.bin")
        with open(os.path.join(self.dir, "map.log"), "w") as log:
            subprocess.run([OPTIONS["reachability_build"], "--out", reachability, "--samples", "20000",
                            "--ik-fill-s", "0", "--threads", "1"], check=True, stdout=log, stderr=log)
        self.log = open(os.path.join(self.dir, "server.log"), "w")
        self.process = subprocess.Popen(
            [OPTIONS["server"], "--port", "0", "--threads", "2", "--sweep-threads", "1", "--token", TOKEN,
             "--db", os.path.join(self.dir, "s.sqlite"), "--reachability", reachability],
            stdout=subprocess.PIPE, stderr=self.log, text=True)
        first = self.process.stdout.readline()
        match = re.search(r"http://127\.0\.0\.1:(\d+)", first)
        if not match:
            self.stop()
            raise RuntimeError(f"the server printed no URL: {first!r}")
        self.port = int(match.group(1))

    def stop(self):
        self.process.terminate()
        try:
            self.process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.process.kill()
        self.log.close()
        shutil.rmtree(self.dir, ignore_errors=True)


def rewritten_schema_files():
    """schema/*.schema.json as the documents must embed them: under their titles, without
    $schema and $id, refs pointing into #/components/schemas."""
    files = {name: load_json(os.path.join(SCHEMA_DIR, name))
             for name in sorted(os.listdir(SCHEMA_DIR)) if name.endswith(".schema.json")}
    titles = {name: schema["title"] for name, schema in files.items()}

    def rewrite(node, own):
        if isinstance(node, dict):
            out = {}
            for key, value in node.items():
                if key == "$ref" and isinstance(value, str):
                    file, _, fragment = value.partition("#")
                    out[key] = "#/components/schemas/" + (titles[file] if file else own) + fragment
                else:
                    out[key] = rewrite(value, own)
            return out
        if isinstance(node, list):
            return [rewrite(item, own) for item in node]
        return node

    out = {}
    for name, schema in files.items():
        body = {k: v for k, v in schema.items() if k not in ("$schema", "$id")}
        out[titles[name]] = rewrite(body, titles[name])
    return out


def operations_of(openapi):
    return {(method.upper(), path) for path, methods in openapi["paths"].items() for method in methods}


def keyword_paths(node, keyword, where=""):
    if isinstance(node, dict):
        for key, value in node.items():
            if key == keyword:
                yield where
            yield from keyword_paths(value, keyword, f"{where}/{key}")
    elif isinstance(node, list):
        for i, item in enumerate(node):
            yield from keyword_paths(item, keyword, f"{where}/{i}")


class Contract:
    """Calls operations and checks each answer against the OpenAPI document; remembers what was
    called and answered, and every mismatch."""

    def __init__(self, port, openapi):
        self.port = port
        self.openapi = openapi
        self.schemas = DocumentSchemas(openapi, Draft202012Validator)
        self.answered = {}  # (METHOD, path template) -> set of statuses
        self.failures = []

    def call(self, method, template, target=None, body=None, headers=None, expect=None, host=None,
             retry_503=False):
        """Sends the request (with the token unless headers say otherwise), checks the answer,
        returns (status, parsed JSON or raw bytes)."""
        target = target or template
        sent = dict(AUTH) if headers is None else dict(headers)
        if body is not None and "Content-Type" not in sent:
            sent["Content-Type"] = "application/json"
        for _ in range(600):
            status, content_type, raw = http_request(self.port, method, target, body, sent, host)
            if not (retry_503 and status == 503):
                break
            self.check(method, template, status, content_type, raw, target)
            time.sleep(0.1)
        value = self.check(method, template, status, content_type, raw, target)
        if expect is not None and status not in (expect if isinstance(expect, tuple) else (expect,)):
            self.failures.append(f"{method} {target}: answered {status}, the test expected {expect}: "
                                 f"{raw[:200]!r}")
        return status, value

    def check(self, method, template, status, content_type, raw, target):
        self.answered.setdefault((method, template), set()).add(status)
        where = f"{method} {target} -> {status}"
        operation = self.openapi["paths"].get(template, {}).get(method.lower())
        if operation is None:
            self.failures.append(f"{where}: {method} {template} is not in the document")
            return None
        response = operation["responses"].get(str(status))
        if response is None:
            self.failures.append(f"{where}: status {status} is not documented for {method} {template}")
            return None
        content = response.get("content")
        if not content:
            if raw:
                self.failures.append(f"{where}: a body where the document gives none")
            return None
        media = content_type.split(";")[0].strip()
        if media not in content:
            self.failures.append(f"{where}: content type {content_type!r} not among {sorted(content)}")
            return None
        schema = content[media].get("schema")
        if schema is None:
            self.failures.append(f"{where}: no schema for {media}")
            return None
        if media == "application/json":
            value = json.loads(raw)
        elif schema.get("format") == "binary":
            if media == "image/png" and not raw.startswith(b"\x89PNG\r\n\x1a\n"):
                self.failures.append(f"{where}: not a PNG")
            return raw
        else:
            value = raw.decode("utf-8")
        for error in self.schemas.errors(schema, value):
            self.failures.append(f"{where}: {error}")
        return value


class WsRecorder(threading.Thread):
    """Reads a /ws session until closed, keeping every message."""

    def __init__(self, ws):
        super().__init__(daemon=True)
        self.ws = ws
        self.messages = []  # (opcode, payload)
        self.lock = threading.Lock()

    def run(self):
        try:
            while True:
                opcode, payload = self.ws.receive()
                if opcode == 8:
                    return
                with self.lock:
                    self.messages.append((opcode, payload))
        except (OSError, ConnectionError):
            return

    def wait_for(self, predicate, seconds=120):
        end = time.time() + seconds
        while time.time() < end:
            with self.lock:
                if any(predicate(op, p) for op, p in self.messages):
                    return True
            time.sleep(0.1)
        return False


def is_text_of_type(kind):
    def predicate(opcode, payload):
        return opcode == 1 and json.loads(payload).get("type") == kind
    return predicate


class ApiContractTest(unittest.TestCase):
    server = None

    @classmethod
    def setUpClass(cls):
        cls.server = Server()
        port = cls.server.port
        status, _, raw = http_request(port, "GET", "/api/openapi.json", headers=AUTH)
        assert status == 200, status
        cls.openapi = json.loads(raw)
        status, _, raw = http_request(port, "GET", "/api/asyncapi.json", headers=AUTH)
        assert status == 200, status
        cls.asyncapi = json.loads(raw)
        cls.contract = Contract(port, cls.openapi)
        cls.ws = WebSocket(port, f"/ws?access_token={TOKEN}")
        cls.recorder = WsRecorder(cls.ws)
        cls.sent_ws = []
        if cls.ws.status == 101:
            cls.recorder.start()
        exercise_every_operation(cls.contract, cls)

    @classmethod
    def tearDownClass(cls):
        if cls.server:
            cls.ws.close()
            cls.server.stop()

    @classmethod
    def send_ws(cls, message):
        cls.sent_ws.append(message)
        cls.ws.send_text(json.dumps(message))

    def test_openapi_document_validates_against_the_official_schema(self):
        self.assertEqual(self.openapi["openapi"], "3.1.0")
        self.assertEqual(errors_of(openapi_validator(), self.openapi), [])
        # 3.0's nullable means nothing in 3.1: a field that may be null must say so in its type.
        self.assertEqual(list(keyword_paths(self.openapi, "nullable")), [])
        for name, schema in self.openapi["components"]["schemas"].items():
            Draft202012Validator.check_schema(schema)

    def test_asyncapi_document_validates_against_the_official_schema(self):
        self.assertEqual(self.asyncapi["asyncapi"], "2.6.0")
        self.assertEqual(errors_of(asyncapi_validator(), self.asyncapi), [])
        self.assertEqual(self.openapi.get("x-asyncapi"), "/api/asyncapi.json")

    def test_documents_embed_the_schema_files(self):
        expected = rewritten_schema_files()
        self.assertEqual(set(expected), {"EpisodeView", "StepSnapshot", "WsServerMessage"})
        for document in (self.openapi, self.asyncapi):
            for title, schema in expected.items():
                self.assertEqual(document["components"]["schemas"][title], schema, title)

    def test_every_operation_answers_as_documented(self):
        self.assertEqual(self.contract.failures, [])

    def test_every_operation_was_exercised_with_a_success_and_an_error(self):
        documented = operations_of(self.openapi)
        called = set(self.contract.answered)
        self.assertEqual(documented - called, set(), "operations never called")
        for operation, statuses in sorted(self.contract.answered.items()):
            self.assertTrue(any(s < 300 for s in statuses), f"{operation}: no success among {statuses}")
            self.assertTrue(any(s >= 400 for s in statuses), f"{operation}: no error among {statuses}")
        total = sum(len(s) for s in self.contract.answered.values())
        print(f"\n{len(called)} operations, {total} (operation, status) pairs answered:", file=sys.stderr)
        for (method, path), statuses in sorted(self.contract.answered.items(), key=lambda kv: kv[0][1]):
            print(f"  {method:6} {path}: {sorted(statuses)}", file=sys.stderr)

    def test_websocket_messages_validate_against_the_asyncapi_messages(self):
        self.assertEqual(self.ws.status, 101)
        schemas = DocumentSchemas(self.asyncapi, Draft7Validator)
        components = self.asyncapi["components"]["messages"]
        channel = self.asyncapi["channels"]["/ws"]

        def names(operation):
            return [m["$ref"].rsplit("/", 1)[1] for m in channel[operation]["message"]["oneOf"]]

        def matching(payload, candidates):
            return [n for n in candidates
                    if components[n]["contentType"] == "application/json"
                    and schemas.valid(components[n]["payload"], payload)]

        for message in self.sent_ws:
            if message.get("op") in ("subscribe", "unsubscribe", "ping"):
                self.assertEqual(len(matching(message, names("publish"))), 1, message)
        seen = {}
        with self.recorder.lock:
            received = list(self.recorder.messages)
        for opcode, payload in received:
            if opcode == 2:
                render = components["render"]
                self.assertIn("render", names("subscribe"))
                n = int.from_bytes(payload[:4], "little")
                header = json.loads(payload[4:4 + n])
                self.assertEqual(schemas.errors(render["x-frame-header"], header), [], header)
                self.assertTrue(payload[4 + n:].startswith(b"\x89PNG"))
                seen["render"] = seen.get("render", 0) + 1
                continue
            value = json.loads(payload)
            found = matching(value, names("subscribe"))
            self.assertEqual(len(found), 1, f"{payload[:200]!r} matches {found}")
            seen[found[0]] = seen.get(found[0], 0) + 1
        print(f"\nWebSocket messages validated: {dict(sorted(seen.items()))}", file=sys.stderr)
        for kind in ("subscription", "pong", "error", "step", "episode", "sweep", "render"):
            self.assertIn(kind, seen)


def wait_until_ended(c, target):
    for _ in range(600):
        _, view = c.call("GET", "/api/episodes/{id}", target, expect=200)
        if view and view["status"] not in ("queued", "running", "paused"):
            return
        time.sleep(0.1)


def exercise_every_operation(c, test):
    """Every operation of the document, on its success and error paths, in an order that gives
    each one the state it needs (a scene, a stepped manual episode, a sweep)."""
    refused = {"Authorization": "Bearer wrong"}
    foreign = dict(AUTH, Origin="http://evil.example")

    c.call("GET", "/api/health", expect=200)
    c.call("GET", "/api/health", host="evil.example", expect=421)
    for document in ("/api/openapi.json", "/api/asyncapi.json"):
        c.call("GET", document, expect=200)
        c.call("GET", document, headers=refused, expect=401)
    c.call("GET", "/api/defaults", expect=200)
    c.call("GET", "/api/defaults", headers={}, expect=401)

    test.send_ws({"op": "subscribe", "topic": "episodes"})
    test.send_ws({"op": "subscribe", "topic": "sweep:sweep-1"})
    test.send_ws({"op": "ping"})
    test.send_ws({"op": "hover"})

    # Scenes.
    c.call("POST", "/api/scenes", body='{"kind": "simple", "seed": 4}', expect=201)
    c.call("POST", "/api/scenes", body='{"kind": "nowhere", "seed": 4}', expect=422)
    c.call("POST", "/api/scenes", body='{"kind": ', expect=400)
    c.call("POST", "/api/scenes", body='{"kind": "simple", "seed": 4}',
           headers=dict(AUTH, **{"Content-Type": "text/plain"}), expect=415)
    c.call("POST", "/api/scenes", body='{"kind": "simple", "seed": 4}', headers=foreign, expect=403)
    # Refused from its headers, before a byte of the body is read.
    c.call("POST", "/api/scenes", headers=dict(AUTH, **{"Content-Type": "application/json",
                                                         "Content-Length": str(2 << 20)}), expect=413)
    c.call("GET", "/api/scenes/{id}", "/api/scenes/scene-1", expect=200)
    c.call("GET", "/api/scenes/{id}", "/api/scenes/scene-x", expect=404)
    c.call("GET", "/api/scenes/{id}/geometry", "/api/scenes/scene-1/geometry", expect=200, retry_503=True)
    c.call("GET", "/api/scenes/{id}/geometry", "/api/scenes/scene-x/geometry", expect=404)
    camera = "/api/scenes/{id}/camera/{image}"
    c.call("GET", camera, "/api/scenes/scene-1/camera/color.png?w=64&h=48", expect=200, retry_503=True)
    c.call("GET", camera, "/api/scenes/scene-1/camera/infrared.png", expect=422)
    c.call("GET", camera, "/api/scenes/scene-1/camera/depth.png?w=wide", expect=400)
    c.call("GET", camera, "/api/scenes/scene-x/camera/color.png", expect=404)
    pick = "/api/scenes/{id}/pick"
    c.call("GET", pick, "/api/scenes/scene-1/pick?u=32&v=30&w=64&h=48", expect=200, retry_503=True)
    c.call("GET", pick, "/api/scenes/scene-1/pick?u=0&v=0&w=64&h=48", expect=200)
    c.call("GET", pick, "/api/scenes/scene-1/pick?v=3", expect=400)
    c.call("GET", pick, "/api/scenes/scene-1/pick?u=640&v=0&w=64&h=48", expect=422)

    # Episodes: one stepped by hand, one never stepped.
    episodes = "/api/episodes"
    c.call("POST", episodes, body='{"scene_id": "scene-1", "policy": "naive", "manual": true}',
           expect=201, retry_503=True)
    test.send_ws({"op": "subscribe", "topic": "render:episode-1:overview:64x48"})
    c.call("POST", episodes, body='{"scene": {"kind": "simple", "seed": 5}, "manual": true}', expect=201)
    c.call("POST", episodes, body='{"scene_id": "scene-1", "policy": "psychic"}', expect=422)
    c.call("POST", episodes, body='{"scene_id": "scene-9"}', expect=404)
    c.call("POST", episodes, body='{"scene_id": "scene-1", "colour": "red"}', expect=400)
    c.call("GET", episodes, expect=200)
    c.call("GET", episodes, "/api/episodes?status=paused&limit=1", expect=200)
    c.call("GET", episodes, "/api/episodes?limit=many", expect=400)
    c.call("GET", episodes, "/api/episodes?limit=100000", expect=422)
    one = "/api/episodes/{id}"
    c.call("GET", one, "/api/episodes/episode-1", expect=200)
    c.call("GET", one, "/api/episodes/episode-x", expect=404)
    step = "/api/episodes/{id}/step"
    c.call("POST", step, "/api/episodes/episode-1/step", expect=200)
    c.call("POST", step, "/api/episodes/episode-x/step", expect=404)
    c.call("GET", one, "/api/episodes/episode-1", expect=200)  # now with a snapshot
    steps = "/api/episodes/{id}/steps"
    c.call("GET", steps, "/api/episodes/episode-1/steps", expect=200)
    c.call("GET", steps, "/api/episodes/episode-x/steps", expect=404)
    render = "/api/episodes/{id}/render/{view}"
    c.call("GET", render, "/api/episodes/episode-1/render/tsdf.png?w=64&h=48", expect=200, retry_503=True)
    c.call("GET", render, "/api/episodes/episode-1/render/sky.png", expect=422)
    c.call("GET", render, "/api/episodes/episode-1/render/paths.png?step=first", expect=400)
    c.call("GET", render, "/api/episodes/episode-2/render/paths.png", expect=409)
    c.call("GET", render, "/api/episodes/episode-x/render/paths.png", expect=404)
    surface = "/api/episodes/{id}/surface.json"
    c.call("GET", surface, "/api/episodes/episode-1/surface.json?step=0", expect=200, retry_503=True)
    c.call("GET", surface, "/api/episodes/episode-1/surface.json?step=7", expect=422)
    c.call("GET", surface, "/api/episodes/episode-1/surface.json?step=one", expect=400)
    c.call("GET", surface, "/api/episodes/episode-2/surface.json", expect=409)
    c.call("GET", surface, "/api/episodes/episode-x/surface.json", expect=404)
    stop = "/api/episodes/{id}/stop"
    c.call("DELETE", one, "/api/episodes/episode-1", expect=409)  # still active
    c.call("POST", stop, "/api/episodes/episode-1/stop", expect=200)
    c.call("POST", stop, "/api/episodes/episode-x/stop", expect=404)
    c.call("POST", stop, "/api/episodes/episode-1/stop", headers=foreign, expect=403)
    test.recorder.wait_for(lambda op, p: op == 2, seconds=60)  # the render topic's frame
    wait_until_ended(c, "/api/episodes/episode-1")
    c.call("POST", stop, "/api/episodes/episode-1/stop", expect=409)  # ended
    c.call("POST", step, "/api/episodes/episode-1/step", expect=409)
    c.call("DELETE", one, "/api/episodes/episode-1", expect=204)
    c.call("DELETE", one, "/api/episodes/episode-1", expect=404)

    # Sweeps: one tiny sweep, stopped at once.
    sweeps = "/api/sweeps"
    c.call("POST", sweeps, body='{"policies": ["naive"], "scene_kinds": ["simple"], "episodes": 1, '
                                '"threads": 1}', expect=201)
    c.call("POST", sweeps, body='{"policies": ["naive"], "episodes": 0}', expect=422)
    c.call("POST", sweeps, body='[1, 2]', expect=400)
    c.call("GET", sweeps, expect=200)
    c.call("GET", sweeps, headers={}, expect=401)
    c.call("GET", "/api/sweeps/{id}", "/api/sweeps/sweep-1", expect=200)
    c.call("GET", "/api/sweeps/{id}", "/api/sweeps/sweep-x", expect=404)
    results = "/api/sweeps/{id}/results"
    for form in ("json", "csv", "episodes.csv", "md"):
        c.call("GET", results, f"/api/sweeps/sweep-1/results?format={form}", expect=200)
    c.call("GET", results, "/api/sweeps/sweep-1/results?format=xlsx", expect=422)
    c.call("GET", results, "/api/sweeps/sweep-x/results", expect=404)
    sweep_stop = "/api/sweeps/{id}/stop"
    c.call("POST", sweep_stop, "/api/sweeps/sweep-1/stop", expect=(200, 409))
    for _ in range(600):  # a stopped sweep lets its running episode finish
        _, view = c.call("GET", "/api/sweeps/{id}", "/api/sweeps/sweep-1", expect=200)
        if view and view["status"] not in ("queued", "running"):
            break
        time.sleep(0.1)
    c.call("POST", sweep_stop, "/api/sweeps/sweep-1/stop", expect=409)
    c.call("POST", sweep_stop, "/api/sweeps/sweep-x/stop", expect=404)
    test.recorder.wait_for(is_text_of_type("sweep"))

    c.call("POST", "/api/stop", expect=200)
    c.call("POST", "/api/stop", headers={}, expect=401)
    c.call("POST", "/api/stop", headers=foreign, expect=403)
    test.send_ws({"op": "unsubscribe", "topic": "episodes"})
    test.recorder.wait_for(lambda op, p: op == 1 and json.loads(p).get("type") == "unsubscribed", 30)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--server", required=True, help="the actpermoma-server executable")
    parser.add_argument("--reachability-build", required=True, help="the apm_reachability_build executable")
    args, rest = parser.parse_known_args()
    OPTIONS["server"] = args.server
    OPTIONS["reachability_build"] = args.reachability_build
    unittest.main(argv=[sys.argv[0], "-v"] + rest)


if __name__ == "__main__":
    main()
