#!/usr/bin/env python3
"""Writes the seed corpora of the libFuzzer targets (tests/fuzz) into OUT/<target>/.

Seeds come from the repository's own data: the scenes (data/scenes, tests/data/scenarios,
api/schemas/examples), the configuration examples (config/), the DBC file (api/can), and a few
requests, client messages, frames and candump lines in the documented formats. Each target reads
a leading selector byte where it has one (see the target's comment)."""
import json
import pathlib
import struct
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = pathlib.Path(sys.argv[1])

OPERATOR = "operator-token-for-tests-0001"  # tests/server/DaemonTestConfig.hpp
VIEWER = "viewer-token-for-tests-00001"


def put(target, name, data):
    d = OUT / target
    d.mkdir(parents=True, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    (d / name).write_bytes(data)


def scenes():
    files = sorted((ROOT / "data/scenes").glob("*.json"))
    files += sorted((ROOT / "api/schemas/examples").glob("scenario*.json"))
    files += sorted((ROOT / "tests/data/scenarios/standard").glob("*.json"))
    return files


def compact(path):
    return json.dumps(json.loads(path.read_text()), separators=(",", ":"))


config = json.loads((ROOT / "config/dockpilotd.example.json").read_text())
vehicle = config["vehicle"]
dock = compact(ROOT / "data/scenes/docking_station.json")
objects = {"objects": [{"id": "ped1", "type": "pedestrian", "length": 0.5, "width": 0.5,
                        "pose": {"x": 1, "y": 2, "yaw": 0},
                        "prediction": [{"t": 0.0, "pose": {"x": 1, "y": 2, "yaw": 0}},
                                       {"t": 1.0, "pose": {"x": 2, "y": 2, "yaw": 0}}]}]}
plan_inline = '{"scenario":%s,"planner":"cascade","budget_s":1,"seed":3,"tree":false}' % dock
plan_by_id = '{"scenario_id":"sc-1","slot":"A","start":{"beta":0,"delta":0,"x":24,"y":10}}'

# fuzz_json_bodies: kind byte (0 scenario, 1 plan request, 2 run request, 3 vehicle,
# 4 dynamic objects, 5 configuration), then the body.
for i, f in enumerate(scenes()):
    put("fuzz_json_bodies", "scenario_%03d_%s" % (i, f.stem), b"\x00" + f.read_bytes())
put("fuzz_json_bodies", "plan_inline", b"\x01" + plan_inline.encode())
put("fuzz_json_bodies", "plan_by_id", b"\x01" + plan_by_id.encode())
put("fuzz_json_bodies", "run", b'\x02{"plan_id":"pl-0123456789abcdef"}')
put("fuzz_json_bodies", "vehicle", b"\x03" + json.dumps(vehicle).encode())
put("fuzz_json_bodies", "dynamic", b"\x04" + json.dumps(objects).encode())
for f in sorted((ROOT / "config").glob("*.json")):
    put("fuzz_json_bodies", "config_" + f.stem, b"\x05" + f.read_bytes())

# fuzz_http_router: caller byte (odd: operator token injected), then the raw request.


def request(method, target, body="", headers=()):
    lines = ["%s %s HTTP/1.1" % (method, target), "Host: 127.0.0.1:8080"]
    lines += list(headers)
    if body or method in ("POST", "PUT"):
        lines += ["Content-Type: application/json", "Content-Length: %d" % len(body.encode())]
    return ("\r\n".join(lines) + "\r\n\r\n" + body).encode()


reqs = {
    "health": request("GET", "/api/v1/health"),
    "whoami": request("GET", "/api/v1/whoami", headers=["Authorization: Bearer " + VIEWER]),
    "scenarios": request("GET", "/api/v1/scenarios?limit=5"),
    "scenario_get": request("GET", "/api/v1/scenarios/sc-1"),
    "scenario_post": request("POST", "/api/v1/scenarios", dock),
    "scenario_put": request("PUT", "/api/v1/scenarios/sc-1", dock),
    "scenario_delete": request("DELETE", "/api/v1/scenarios/sc-%41"),
    "plans": request("GET", "/api/v1/plans"),
    "plan_get": request("GET", "/api/v1/plans/pl-1?tree=true"),
    "plan_post": request("POST", "/api/v1/plans", plan_inline),
    "runs": request("GET", "/api/v1/runs"),
    "run_post": request("POST", "/api/v1/runs", '{"plan_id":"pl-1"}'),
    "vehicle_get": request("GET", "/api/v1/vehicle"),
    "vehicle_put": request("PUT", "/api/v1/vehicle", json.dumps(vehicle)),
    "dynamic_post": request("POST", "/api/v1/dynamic-objects", json.dumps(objects)),
    "dynamic_delete": request("DELETE", "/api/v1/dynamic-objects/a%2Fb"),
    "events": request("GET", "/api/v1/events?limit=10"),
    "metrics": request("GET", "/metrics"),
    "estop": request("POST", "/api/v1/emergency-stop", "",
                     ["Authorization: Bearer " + VIEWER]),
    "static": request("GET", "/index.html", headers=['If-None-Match: "abc"']),
    "head": request("HEAD", "/api/v1/health"),
    "options": request("OPTIONS", "/api/v1/scenarios"),
    "chunked": b"POST /api/v1/scenarios HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n"
               b"Content-Type: application/json\r\n\r\n4\r\n{\"a\"\r\n3\r\n:1}\r\n0\r\n\r\n",
    "ws_upgrade": request("GET", "/api/v1/telemetry?token=" + VIEWER,
                          headers=["Connection: Upgrade", "Upgrade: websocket",
                                   "Sec-WebSocket-Version: 13",
                                   "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==",
                                   "Sec-WebSocket-Protocol: foxglove.websocket.v1, bearer."
                                   + OPERATOR]),
    "bad_utf8": request("GET", "/api/%FF"),
}
for name, raw in reqs.items():
    put("fuzz_http_router", name + "_anon", b"\x00" + raw)
    put("fuzz_http_router", name + "_op", b"\x01" + raw)

# fuzz_foxglove: client text messages separated by NUL bytes.
fox = [
    '{"op":"subscribe","subscriptions":[{"id":1,"channelId":1},{"id":2,"channelId":2}]}',
    '{"op":"unsubscribe","subscriptionIds":[1,2]}',
    '{"op":"subscribe","subscriptions":[{"id":7,"channelId":1}]}\0'
    '{"op":"unsubscribe","subscriptionIds":[7]}',
    '{"op":"advertise","channels":[]}',
]
for i, m in enumerate(fox):
    put("fuzz_foxglove", "msg_%d" % i, m)

# fuzz_can_frame: mode byte (even: struct can_frame wire bytes; odd: a message index and data,
# the target fills in the checksum).
CAN_EFF, CAN_ERR = 0x80000000, 0x20000000
ids = [0x100, 0x110, 0x111, 0x210, 0x211, 0x220, 0x221]
for i, cid in enumerate(ids):
    put("fuzz_can_frame", "wire_%03x" % cid,
        b"\x00" + struct.pack("<IB3x8s", cid, 8, bytes(range(i, i + 8))))
    put("fuzz_can_frame", "msg_%d" % i, bytes([1, i]) + bytes(8))
put("fuzz_can_frame", "wire_ext", b"\x00" + struct.pack("<IB3x8s", CAN_EFF | 0x1ABCDEF, 2, bytes(8)))
put("fuzz_can_frame", "wire_err",
    b"\x00" + struct.pack("<IB3x8s", CAN_ERR | 0x40, 8, b"\x00\x04" + bytes(6)))

# fuzz_dbc: the message set.
put("fuzz_dbc", "dockpilot.dbc", (ROOT / "api/can/dockpilot.dbc").read_bytes())

# fuzz_candump: lines in candump -l format (tests/can/CandumpLogTest.cpp).
lines = [
    "(1700000000.123456) vcan0 123#DEADBEEF00112233",
    "(0000000000.000005) vcan0 01ABCDEF#DEAD",
    "(0000000000.000005) vcan0 7FF#R4",
    "(0000000000.000005) vcan0 20000040#0000000000000000",
    "(1700000000.123456) dpbus0 210#0123456789ABCDEF",
    "(1700000000.000001) can1 321#",
]
for i, ln in enumerate(lines):
    put("fuzz_candump", "line_%d" % i, ln + "\n")
put("fuzz_candump", "log", "\n".join(lines) + "\n")
