#!/usr/bin/env python3
"""Load benchmark of dockpilotd: REST latency p50/p99 and throughput while a run is active and
N WebSocket telemetry clients are connected, with the control loop's period figures and deadline
misses read from /metrics. Starts its own daemon on a free loopback port with a temporary
database (standard library only).

  tools/bench/daemon_load.py --daemon build/server/daemon/dockpilotd [--rate 500] [--seconds 10]
                             [--ws 20] [--connections 4]

Timing figures on a shared machine are noisy; the printout says what was measured.
"""
import argparse, base64, json, os, signal, socket, sys, tempfile, threading, time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tools", "harness"))
from dockpilot_client import daemon_config, parse_metrics, start_daemon  # noqa: E402

OP = "bench-operator-token-000000001"
VIEW = "bench-viewer-token-0000000001"


class Conn:
    """HTTP/1.1 keep-alive connection."""

    def __init__(self, port):
        self.s = socket.create_connection(("127.0.0.1", port))
        self.s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.buf = b""

    def request(self, method, path, body=None, token=OP):
        data = json.dumps(body).encode() if body is not None else b""
        head = f"{method} {path} HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer {token}\r\nContent-Length: {len(data)}\r\n"
        if data:
            head += "Content-Type: application/json\r\n"
        self.s.sendall(head.encode() + b"\r\n" + data)
        while b"\r\n\r\n" not in self.buf:
            self.buf += self.s.recv(65536)
        hdr, self.buf = self.buf.split(b"\r\n\r\n", 1)
        status = int(hdr.split(b" ", 2)[1])
        length = 0
        for line in hdr.split(b"\r\n")[1:]:
            k, v = line.split(b":", 1)
            if k.strip().lower() == b"content-length":
                length = int(v)
        while len(self.buf) < length:
            self.buf += self.s.recv(65536)
        payload, self.buf = self.buf[:length], self.buf[length:]
        return status, payload


def ws_client(port, stop, counter):
    s = socket.create_connection(("127.0.0.1", port))
    key = base64.b64encode(os.urandom(16)).decode()
    s.sendall((f"GET /api/v1/telemetry?token={VIEW} HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\n"
               f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n").encode())
    s.settimeout(1.0)
    while not stop.is_set():
        try:
            n = len(s.recv(65536))
        except socket.timeout:
            continue
        if n == 0:
            break
        counter[0] += n
    s.close()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--daemon", default=os.path.join(ROOT, "build/server/daemon/dockpilotd"))
    ap.add_argument("--rate", type=float, default=500.0, help="target REST requests per second")
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--ws", type=int, default=20)
    ap.add_argument("--connections", type=int, default=4)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="dockpilotd-bench-")
    proc, port = start_daemon(a.daemon, tmp, daemon_config(tmp, OP, VIEW, http={"io_threads": 2}),
                              log=sys.stderr)
    try:
        c = Conn(port)
        scen = {"format_version": 1, "name": "bench", "workspace": {"x_min": -10, "y_min": -20, "x_max": 200, "y_max": 40},
                "initial": {"beta": 0, "delta": 0, "x": 170, "y": 10},
                "slots": [{"id": "A", "pose": {"x": 20, "y": 10, "yaw": 0}, "width": 3.5, "depth": 18}], "target_slot": "A"}
        st, body = c.request("POST", "/api/v1/scenarios", scen)
        sid = json.loads(body)["id"]
        st, body = c.request("POST", "/api/v1/plans", {"scenario_id": sid, "planner": "direct"})
        pid = json.loads(body)["id"]
        while json.loads(c.request("GET", f"/api/v1/plans/{pid}")[1])["status"] in ("queued", "running"):
            time.sleep(0.01)
        st, body = c.request("POST", "/api/v1/runs", {"plan_id": pid})
        assert st == 201, body
        rid = json.loads(body)["id"]
        stop = threading.Event()
        ws_bytes = [0]
        wss = [threading.Thread(target=ws_client, args=(port, stop, ws_bytes)) for _ in range(a.ws)]
        for t in wss:
            t.start()
        time.sleep(1.0)
        before = metrics(c)
        lat, statuses = [], {}
        lock = threading.Lock()
        per_conn = a.rate / a.connections
        t_end = time.monotonic() + a.seconds

        def worker():
            cc = Conn(port)
            paths = ["/api/v1/health", f"/api/v1/runs/{rid}", "/api/v1/scenarios", "/api/v1/vehicle"]
            k = 0
            nxt = time.monotonic()
            while True:
                now = time.monotonic()
                if now >= t_end:
                    break
                if now < nxt:
                    time.sleep(nxt - now)
                t0 = time.perf_counter()
                s, _ = cc.request("GET", paths[k % len(paths)], token=VIEW)
                dt = time.perf_counter() - t0
                with lock:
                    lat.append(dt)
                    statuses[s] = statuses.get(s, 0) + 1
                k += 1
                nxt += 1.0 / per_conn

        t0 = time.monotonic()
        ws_ = [threading.Thread(target=worker) for _ in range(a.connections)]
        for t in ws_:
            t.start()
        for t in ws_:
            t.join()
        elapsed = time.monotonic() - t0
        after = metrics(c)
        stop.set()
        for t in wss:
            t.join()
        run = json.loads(c.request("GET", f"/api/v1/runs/{rid}")[1])
        lat.sort()
        pct = lambda p: lat[min(len(lat) - 1, int(p * len(lat)))] * 1e3
        ticks = after["dockpilot_control_ticks_total"] - before["dockpilot_control_ticks_total"]
        misses = after["dockpilot_control_deadline_misses_total"] - before["dockpilot_control_deadline_misses_total"]
        print(f"REST: {len(lat)} requests in {elapsed:.1f} s = {len(lat) / elapsed:.0f} req/s "
              f"(target {a.rate:.0f}), statuses {statuses}")
        print(f"REST latency: p50 {pct(0.50):.2f} ms, p99 {pct(0.99):.2f} ms, max {lat[-1] * 1e3:.2f} ms")
        print(f"WebSocket: {a.ws} clients, {ws_bytes[0] / elapsed / 1024:.0f} KiB/s received in total, "
              f"dropped messages {after['dockpilot_telemetry_dropped_total']:.0f}")
        print(f"control loop during the load: {ticks:.0f} periods, {misses:.0f} deadline misses, "
              f"p99 period <= {period_p99(before, after):.2f} ms (histogram bound), "
              f"max period since start {after['dockpilot_control_period_max_seconds'] * 1e3:.2f} ms; "
              f"run still {run['status']}")
    finally:
        proc.send_signal(signal.SIGTERM)
        code = proc.wait(timeout=30)
        print(f"daemon exit code {code}")


def metrics(c):
    return parse_metrics(c.request("GET", "/metrics", token=VIEW)[1].decode())


def period_p99(before, after):
    buckets = sorted((float(k.split('le="')[1].rstrip('"}')), k) for k in after
                     if k.startswith("dockpilot_control_period_seconds_bucket") and "+Inf" not in k)
    total = after['dockpilot_control_period_seconds_count'] - before['dockpilot_control_period_seconds_count']
    for le, k in buckets:
        if after[k] - before.get(k, 0) >= 0.99 * total:
            return le * 1e3
    return float("inf")


if __name__ == "__main__":
    sys.exit(main())
