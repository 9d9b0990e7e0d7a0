#!/usr/bin/env python3
"""Test harness: drives one scenario through dockpilotd's API the way a fleet system would:
create the scenario, plan, start a run on the (simulated) truck, watch the WebSocket telemetry
until the run ends, then read the run back with its metrics (5.1) and stored telemetry.
Standard library only. Exit 0 when the truck parked and the stored run agrees, 1 otherwise.

Against a running daemon (docker/compose.yaml's harness service):
  tools/harness/drive_scenario.py --url http://dockpilotd:8080 --token OPERATOR_TOKEN
On its own daemon (loopback, free port, temporary database; the ctest test harness_drive_scenario):
  tools/harness/drive_scenario.py --daemon build/server/daemon/dockpilotd
Options: --scenario FILE (scenario JSON; default: a docking scene lined up with slot A),
  --planner NAME (default cascade), --seed N, --budget-s S, --timeout-s S (default 120).
"""
import argparse, json, os, shutil, signal, socket, sys, tempfile, time, urllib.parse

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from dockpilot_client import Api, ApiError, WebSocket, daemon_config, start_daemon  # noqa: E402

OPERATOR = "harness-operator-token-00000001"
VIEWER = "harness-viewer-token-000000001"

# A docking station: slot A at (20, 10) facing +x, the truck-trailer 12 m ahead of it.
DEFAULT_SCENARIO = {
    "format_version": 1, "name": "harness-dock",
    "workspace": {"x_min": -10, "y_min": -20, "x_max": 90, "y_max": 40},
    "initial": {"beta": 0, "delta": 0, "x": 32, "y": 10},
    "slots": [{"id": "A", "pose": {"x": 20, "y": 10, "yaw": 0}, "width": 3.5, "depth": 18}],
    "target_slot": "A",
}


def log(msg):
    print(f"harness: {msg}", flush=True)


def wait_health(api, seconds=30):
    deadline = time.monotonic() + seconds
    while True:
        try:
            if api.request("GET", "/api/v1/health")[0] == 200:
                return
        except OSError:
            pass
        if time.monotonic() > deadline:
            raise ApiError("the daemon did not answer /api/v1/health")
        time.sleep(0.2)


def drive(api, host, port, scenario, planner, seed, budget_s, timeout_s):
    """Returns a list of failed checks (empty: parked and consistent)."""
    failures = []
    sid = api.expect(201, "POST", "/api/v1/scenarios", scenario)["id"]
    log(f"scenario {sid} created ({scenario.get('name')})")

    job = api.expect(202, "POST", "/api/v1/plans",
                     {"scenario_id": sid, "planner": planner, "seed": seed, "budget_s": budget_s})
    pid = job["id"]
    while True:
        plan = api.expect(200, "GET", f"/api/v1/plans/{pid}")
        if plan["status"] not in ("queued", "running"):
            break
        time.sleep(0.05)
    if plan["status"] != "succeeded":
        return [f"plan {pid} {plan['status']}: {plan.get('outcome')} ({plan.get('reason')})"]
    mans = plan["plan"]["maneuvers"]
    log(f"plan {pid} by {plan['plan']['planner']}: {len(mans)} maneuver(s), "
        f"{sum(m['samples'][-1]['s'] for m in mans):.1f} m, {plan['stats'].get('elapsed_ms', 0):.0f} ms")

    token = urllib.parse.quote(api.token)
    ws = WebSocket(host, port, f"/api/v1/telemetry?token={token}")
    run = api.expect(201, "POST", "/api/v1/runs", {"plan_id": pid})
    rid = run["id"]
    log(f"run {rid} started")
    states, seen, ended, last = 0, set(), None, None
    deadline = time.monotonic() + timeout_s
    while ended is None and time.monotonic() < deadline:
        try:
            _, data = ws.recv(timeout=5)
        except socket.timeout:
            continue
        msg = json.loads(data)
        if msg.get("type") == "telemetry" and msg.get("run_id") == rid:
            states += 1
            last = msg["state"]
            seen.add(last["state"])
        elif msg.get("type") == "event" and msg.get("run_id") == rid:
            if msg.get("kind") == "run_ended":
                ended = msg
    ws.close()
    if ended is None:
        failures.append(f"run {rid} did not end within {timeout_s} s")
        api.request("POST", f"/api/v1/runs/{rid}/stop")
        return failures
    log(f"telemetry: {states} state messages of the run, states {sorted(seen)}; "
        f"run_ended {ended.get('status')}")
    if ended.get("status") != "parked":
        failures.append(f"run ended {ended.get('status')}: {ended.get('reason')}")
    if states < 10:
        failures.append(f"only {states} telemetry messages of the run")

    # Read the run back: status, metrics of 5.1, every control sample stored.
    for _ in range(100):
        stored = api.expect(200, "GET", f"/api/v1/runs/{rid}")
        if stored["status"] != "active":
            break
        time.sleep(0.05)
    m = stored.get("metrics") or {}
    log(f"stored run: {stored['status']}, {stored.get('telemetry_samples')} samples, "
        f"ef_lat {m.get('ef_lat_m')} m, ef_delta {m.get('ef_delta_deg')} deg, success {m.get('success')}")
    if stored["status"] != ended.get("status"):
        failures.append(f"stored status {stored['status']} != event status {ended.get('status')}")
    if not m.get("success"):
        failures.append(f"metrics say not successful: {m}")
    samples, nxt = [], 0
    while nxt is not None:  # paged: next_seq is null after the last page
        page = api.expect(200, "GET", f"/api/v1/runs/{rid}/telemetry?from_seq={nxt}&limit=10000")
        samples += page["samples"]
        nxt = page["next_seq"]
    if len(samples) != stored.get("telemetry_samples"):
        failures.append(f"{len(samples)} telemetry samples read, run says {stored.get('telemetry_samples')}")
    if samples and [s["seq"] for s in samples] != list(range(len(samples))):
        failures.append("stored telemetry has holes (seq not 0..n-1)")
    if samples and abs(samples[-1]["v"]) > 1e-3:
        failures.append(f"last stored sample still moving: v = {samples[-1]['v']}")
    return failures


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    where = ap.add_mutually_exclusive_group(required=True)
    where.add_argument("--daemon", help="dockpilotd binary to start on a loopback port with a temporary DB")
    where.add_argument("--url", help="base URL of a running daemon, e.g. http://dockpilotd:8080")
    ap.add_argument("--token", default=os.environ.get("DOCKPILOT_TOKEN"), help="operator token (--url)")
    ap.add_argument("--scenario", help="scenario JSON file (default: a built-in docking scene)")
    ap.add_argument("--planner", default="cascade", help="cascade, iam, clrrt or direct")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--budget-s", type=float, default=10.0)
    ap.add_argument("--timeout-s", type=float, default=120.0)
    a = ap.parse_args()
    scenario = DEFAULT_SCENARIO
    if a.scenario:
        with open(a.scenario) as f:
            scenario = json.load(f)

    proc, tmp, failures = None, None, []
    try:
        if a.daemon:
            tmp = tempfile.mkdtemp(prefix="dockpilot-harness-")
            proc, port = start_daemon(a.daemon, tmp, daemon_config(tmp, OPERATOR, VIEWER))
            host, token = "127.0.0.1", OPERATOR
            log(f"started {a.daemon} on 127.0.0.1:{port} (db in {tmp})")
        else:
            u = urllib.parse.urlparse(a.url)
            host, port, token = u.hostname, u.port or 80, a.token
            if not token:
                ap.error("--url needs --token or DOCKPILOT_TOKEN")
        api = Api(host, port, token)
        wait_health(api)
        failures += drive(api, host, port, scenario, a.planner, a.seed, a.budget_s, a.timeout_s)
    except (ApiError, OSError, EOFError, RuntimeError, KeyError, ValueError) as e:
        failures.append(f"{type(e).__name__}: {e}")
    finally:
        if proc is not None:
            proc.send_signal(signal.SIGTERM)
            try:
                code = proc.wait(timeout=30)
            except Exception:
                proc.kill()
                code = "killed"
            if code != 0:
                failures.append(f"daemon exit code {code} after SIGTERM")
            shutil.rmtree(tmp, ignore_errors=True)
    for f in failures:
        log(f"FAILED: {f}")
    log("parked: OK" if not failures else f"{len(failures)} check(s) failed")
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
