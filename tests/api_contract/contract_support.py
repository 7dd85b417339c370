"""What the API contract test needs besides the test itself: the official OpenAPI 3.1 and
AsyncAPI 2.6.0 schemas vendored in spec_schemas/ (resolved offline), validators for a value
against a schema the served document gives, a tiny HTTP helper and a raw WebSocket client."""

import base64
import http.client
import json
import os
import socket
import struct

import jsonschema
from jsonschema import Draft7Validator, Draft202012Validator, RefResolver

HERE = os.path.dirname(os.path.abspath(__file__))
SPEC_DIR = os.path.join(HERE, "spec_schemas")


def load_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def _no_network(uri):
    raise jsonschema.RefResolutionError(f"{uri} is not vendored in {SPEC_DIR}: no network at test time")


def _offline_resolver(root, extra_store):
    """A resolver for `root` that knows the vendored documents and jsonschema's bundled
    meta-schemas, and refuses to fetch anything."""
    resolver = RefResolver.from_schema(root, handlers={"http": _no_network, "https": _no_network})
    resolver.store.update(extra_store)
    return resolver


def openapi_validator():
    """The official OpenAPI 3.1 schema with its OAS dialect (schema-base: every Schema Object is
    checked against the dialect too)."""
    store = {}
    for name in ("openapi-3.1.schema.json", "openapi-3.1.dialect-base.schema.json",
                 "openapi-3.1.meta-base.schema.json"):
        schema = load_json(os.path.join(SPEC_DIR, name))
        store[schema["$id"]] = schema
    base = load_json(os.path.join(SPEC_DIR, "openapi-3.1.schema-base.json"))
    return Draft202012Validator(base, resolver=_offline_resolver(base, store))


def asyncapi_validator():
    """The official AsyncAPI 2.6.0 schema; its definitions are bundled under their $ids."""
    schema = load_json(os.path.join(SPEC_DIR, "asyncapi-2.6.0.schema.json"))
    store = {d["$id"]: d for d in schema["definitions"].values() if "$id" in d}
    return Draft7Validator(schema, resolver=_offline_resolver(schema, store))


def errors_of(validator, value):
    return sorted(f"{'/'.join(map(str, e.absolute_path)) or '(root)'}: {e.message[:300]}"
                  for e in validator.iter_errors(value))


class DocumentSchemas:
    """Validates values against schemas inside a served document (their $refs point into it)."""

    def __init__(self, document, validator_class):
        self.document = document
        self.validator_class = validator_class
        self.resolver = _offline_resolver(document, {})

    def errors(self, schema, value):
        return errors_of(self.validator_class(schema, resolver=self.resolver), value)

    def valid(self, schema, value):
        return not self.errors(schema, value)


def http_request(port, method, target, body=None, headers=None, host=None):
    """One request on its own connection: (status, content type, body bytes)."""
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=120)
    try:
        conn.putrequest(method, target, skip_host=True, skip_accept_encoding=True)
        conn.putheader("Host", host or f"127.0.0.1:{port}")
        data = body.encode() if isinstance(body, str) else body
        for name, value in (headers or {}).items():
            conn.putheader(name, value)
        if data is not None:
            conn.putheader("Content-Length", str(len(data)))
        conn.endheaders(data)
        response = conn.getresponse()
        return response.status, response.getheader("Content-Type", ""), response.read()
    finally:
        conn.close()


class WebSocket:
    """A client of RFC 6455, just enough for /ws: the upgrade, masked text frames out, unmasked
    text and binary frames in (fragmented messages joined), pings answered by the server."""

    def __init__(self, port, target):
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=60)
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall((f"GET {target} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
                           f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\n"
                           "Sec-WebSocket-Version: 13\r\n\r\n").encode())
        head = b""
        while b"\r\n\r\n" not in head:
            chunk = self.sock.recv(1)
            if not chunk:
                raise ConnectionError("closed during the upgrade")
            head += chunk
        self.status = int(head.split(b" ", 2)[1])
        self.sock.settimeout(None)  # a reader thread waits as long as the session lasts

    def _exactly(self, n):
        data = b""
        while len(data) < n:
            chunk = self.sock.recv(n - len(data))
            if not chunk:
                raise ConnectionError("closed")
            data += chunk
        return data

    def send_text(self, text):
        self._send(0x81, text.encode())

    def _send(self, first_byte, payload):
        mask = os.urandom(4)
        n = len(payload)
        head = bytes([first_byte])
        if n < 126:
            head += bytes([0x80 | n])
        elif n < 65536:
            head += bytes([0x80 | 126]) + struct.pack(">H", n)
        else:
            head += bytes([0x80 | 127]) + struct.pack(">Q", n)
        self.sock.sendall(head + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))

    def receive(self):
        """(opcode, payload) of the next whole message: 1 text, 2 binary, 8 close."""
        opcode, parts = None, []
        while True:
            b0, b1 = self._exactly(2)
            n = b1 & 0x7F
            if n == 126:
                n = struct.unpack(">H", self._exactly(2))[0]
            elif n == 127:
                n = struct.unpack(">Q", self._exactly(8))[0]
            payload = self._exactly(n)
            op = b0 & 0x0F
            if op >= 8:  # control frames may come between fragments
                if op == 8:
                    return 8, payload
                if op == 9:
                    self._send(0x8A, payload)  # pong
                continue
            if op != 0:
                opcode = op
            parts.append(payload)
            if b0 & 0x80:
                return opcode, b"".join(parts)

    def close(self):
        try:
            self.sock.shutdown(socket.SHUT_RDWR)  # wakes a reader blocked in recv
        except OSError:
            pass
        self.sock.close()
