"""Minimal dockpilotd client (Python standard library only), shared by the scenario harness
(tools/harness/drive_scenario.py) and the load benchmark (tools/bench/daemon_load.py):
start a daemon on a free loopback port with a temporary database, REST over http.client, and a
small RFC 6455 WebSocket client for /api/v1/telemetry.
"""
import base64, http.client, json, os, socket, struct, subprocess, time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
VEHICLE = {"L1": 9.0, "L2": 3.6, "H": 0.6, "alpha_max": 0.68, "alpha_rate_max": 0.6, "gamma_max": 0.785,
           "truck": {"length": 6.0, "width": 2.55, "rear_overhang": 1.0},
           "trailer": {"length": 13.6, "width": 2.55, "rear_overhang": 3.1}}


def daemon_config(tmp, operator_token, viewer_token, **sections):
    """A complete configuration with the repository's schemas and migrations and a database in
    `tmp`; keyword arguments add or replace top-level sections ("http", "control", ...)."""
    cfg = {
        "db": os.path.join(tmp, "dockpilot.db"),
        "log_level": "warn",
        "paths": {"schemas": os.path.join(ROOT, "api/schemas"), "migrations": os.path.join(ROOT, "migrations")},
        "vehicle": VEHICLE,
        "tokens": [{"name": "client-operator", "role": "operator", "token": operator_token},
                   {"name": "client-viewer", "role": "viewer", "token": viewer_token}],
        "can": {"transport": "sim"},
    }
    cfg.update(sections)
    return cfg


def start_daemon(binary, tmp, cfg, log=None):
    """Starts `binary` with `cfg` on 127.0.0.1 and an OS-chosen port; returns (process, port).
    Raises RuntimeError (with the daemon's output) when it does not come up within 20 s."""
    path = os.path.join(tmp, "config.json")
    with open(path, "w") as f:
        json.dump(cfg, f)
    portfile = os.path.join(tmp, "port")
    out = log if log is not None else subprocess.DEVNULL
    proc = subprocess.Popen([binary, "--config", path, "--listen", "127.0.0.1:0", "--port-file", portfile],
                            stdout=out, stderr=subprocess.STDOUT)
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"{binary} exited with {proc.returncode} during start-up")
        if os.path.exists(portfile):
            text = open(portfile).read().strip()
            if text:
                return proc, int(text)
        time.sleep(0.02)
    proc.kill()
    raise RuntimeError(f"{binary} did not start listening within 20 s")


class ApiError(RuntimeError):
    pass


class Api:
    """REST client on one keep-alive connection. request() returns (status, parsed JSON or text)."""

    def __init__(self, host, port, token, timeout=30):
        self.host, self.port, self.token, self.timeout = host, port, token, timeout
        self.conn = http.client.HTTPConnection(host, port, timeout=timeout)

    def request(self, method, path, body=None):
        data = json.dumps(body).encode() if body is not None else None
        headers = {"Authorization": f"Bearer {self.token}"} if self.token else {}
        if data is not None:
            headers["Content-Type"] = "application/json"
        for attempt in (0, 1):  # one retry when the daemon closed an idle keep-alive connection
            try:
                self.conn.request(method, path, body=data, headers=headers)
                resp = self.conn.getresponse()
                raw = resp.read()
                break
            except (http.client.RemoteDisconnected, ConnectionResetError, BrokenPipeError):
                self.conn.close()
                self.conn = http.client.HTTPConnection(self.host, self.port, timeout=self.timeout)
                if attempt:
                    raise
        ctype = resp.getheader("Content-Type", "")
        return resp.status, (json.loads(raw) if raw and "json" in ctype else raw.decode())

    def expect(self, status, method, path, body=None):
        """request() that raises ApiError unless the answer has `status`; returns the body."""
        got, doc = self.request(method, path, body)
        if got != status:
            raise ApiError(f"{method} {path}: expected {status}, got {got}: {doc}")
        return doc

    def metrics(self):
        """/metrics as {sample name with labels: value}."""
        _, text = self.request("GET", "/metrics")
        return parse_metrics(text)


def parse_metrics(text):
    out = {}
    for line in text.splitlines():
        if line.startswith("#") or " " not in line:
            continue
        k, v = line.rsplit(" ", 1)
        out[k] = float(v)
    return out


class WebSocket:
    """Client side of RFC 6455, enough for the telemetry endpoint: text/binary messages,
    fragmented messages, ping -> pong, close. Client frames are masked as the RFC requires."""

    def __init__(self, host, port, path, headers=None, timeout=10):
        self.sock = socket.create_connection((host, port), timeout=timeout)
        key = base64.b64encode(os.urandom(16)).decode()
        lines = [f"GET {path} HTTP/1.1", f"Host: {host}:{port}", "Upgrade: websocket", "Connection: Upgrade",
                 f"Sec-WebSocket-Key: {key}", "Sec-WebSocket-Version: 13"]
        lines += [f"{k}: {v}" for k, v in (headers or {}).items()]
        self.sock.sendall(("\r\n".join(lines) + "\r\n\r\n").encode())
        self.buf = b""
        while b"\r\n\r\n" not in self.buf:
            chunk = self.sock.recv(4096)
            if not chunk:
                raise ApiError(f"WebSocket {path}: connection closed during the handshake")
            self.buf += chunk
        head, self.buf = self.buf.split(b"\r\n\r\n", 1)
        status = head.split(b"\r\n", 1)[0].decode()
        if " 101 " not in status + " ":
            raise ApiError(f"WebSocket {path}: handshake refused: {status}")

    def _read(self, n):
        while len(self.buf) < n:
            chunk = self.sock.recv(65536)
            if not chunk:
                raise EOFError("WebSocket closed by the server")
            self.buf += chunk
        out, self.buf = self.buf[:n], self.buf[n:]
        return out

    def _send(self, opcode, payload=b""):
        mask = os.urandom(4)
        n = len(payload)
        head = bytes([0x80 | opcode])
        if n < 126:
            head += bytes([0x80 | n])
        elif n < 65536:
            head += bytes([0x80 | 126]) + struct.pack("!H", n)
        else:
            head += bytes([0x80 | 127]) + struct.pack("!Q", n)
        masked = bytes(b ^ mask[i % 4] for i, b in enumerate(payload))
        self.sock.sendall(head + mask + masked)

    def send_text(self, text):
        self._send(0x1, text.encode())

    def recv(self, timeout=None):
        """The next data message as (is_binary, bytes); raises socket.timeout or EOFError."""
        self.sock.settimeout(timeout)
        parts, kind = [], None
        while True:
            b0, b1 = self._read(2)
            opcode, fin, n = b0 & 0x0F, b0 & 0x80, b1 & 0x7F
            if n == 126:
                n = struct.unpack("!H", self._read(2))[0]
            elif n == 127:
                n = struct.unpack("!Q", self._read(8))[0]
            mask = self._read(4) if b1 & 0x80 else None
            payload = self._read(n)
            if mask:
                payload = bytes(b ^ mask[i % 4] for i, b in enumerate(payload))
            if opcode == 0x8:
                raise EOFError("WebSocket closed by the server")
            if opcode == 0x9:
                self._send(0xA, payload)
                continue
            if opcode == 0xA:
                continue
            if opcode in (0x1, 0x2):
                kind = opcode
            parts.append(payload)
            if fin:
                return kind == 0x2, b"".join(parts)

    def close(self):
        try:
            self._send(0x8, struct.pack("!H", 1000))
        except OSError:
            pass
        self.sock.close()
