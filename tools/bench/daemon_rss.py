#!/usr/bin/env python3
"""Resident memory of dockpilotd under planning load (issue 14 item 4). Not a test: it prints the
figures (and --json writes them) for docs/daemon.md.

Starts its own dockpilotd (simulated truck, loopback, free port, temporary database), then:
  1. flood 1: --flood (50) concurrent POST /api/v1/plans, waits until every accepted plan ended;
  2. --plans (1000) plans, --in-flight (4) at a time;
  3. floods 2..--floods (5) as in 1;
reading VmRSS from /proc/PID/status after each step (and fresh, before any plan). A request the
daemon refuses (503, queue full) is counted, not retried. Target: every figure after flood 1
within 20 % of the figure after flood 1.

  tools/bench/daemon_rss.py --daemon build/server/daemon/dockpilotd [--planner cascade]
      [--plans 1000] [--flood 50] [--floods 5] [--budget-s 2] [--tree] [--json out.json]
Standard library only.
"""
import argparse, json, os, shutil, subprocess, sys, tempfile, threading, time
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "harness"))
from dockpilot_client import Api, daemon_config, start_daemon  # noqa: E402

OPERATOR = "rss-bench-operator-token-0001"
VIEWER = "rss-bench-viewer-token-00001"

# Slot A at (20, 10) facing +x; the rig starts at (x0, 10): each plan gets its own start so the
# planner does real work and no two plans are the same.
SCENARIO = {
    "format_version": 1, "name": "rss-dock",
    "workspace": {"x_min": -10, "y_min": -20, "x_max": 90, "y_max": 40},
    "initial": {"beta": 0, "delta": 0, "x": 40, "y": 10},
    "slots": [{"id": "A", "pose": {"x": 20, "y": 10, "yaw": 0}, "width": 3.5, "depth": 18}],
    "target_slot": "A",
}


def rss_kib(pid, field="VmRSS"):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    raise RuntimeError("no " + field)


def rss_parts(pid):
    """(anonymous, file-backed) resident KiB: the heap's share vs the binary's pages touched."""
    return rss_kib(pid, "RssAnon"), rss_kib(pid, "RssFile")


class Load:
    def __init__(self, port, sid, args):
        self.port, self.sid, self.args = port, sid, args
        self.n = 0
        self.lock = threading.Lock()
        self.refused = 0
        self.outcomes = {}

    def one(self):
        api = Api("127.0.0.1", self.port, OPERATOR, timeout=120)
        with self.lock:
            self.n += 1
            i = self.n
        body = {"scenario_id": self.sid, "planner": self.args.planner, "seed": i,
                "budget_s": self.args.budget_s, "tree": self.args.tree,
                "start": {"beta": 0.0, "delta": 0.0, "x": 32.0 + (i % 40) * 0.5, "y": 10.0 + (i % 7) * 0.3}}
        status, doc = api.request("POST", "/api/v1/plans", body)[:2]
        if status == 503:
            with self.lock:
                self.refused += 1
            return
        if status != 202:
            raise RuntimeError(f"POST /plans: {status} {doc}")
        pid = doc["id"]
        while True:
            status, plan = api.request("GET", f"/api/v1/plans/{pid}")[:2]
            if status == 200 and plan["status"] not in ("queued", "running"):
                with self.lock:
                    self.outcomes[plan["status"]] = self.outcomes.get(plan["status"], 0) + 1
                return
            time.sleep(0.05)

    def run(self, total, in_flight):
        with ThreadPoolExecutor(max_workers=in_flight) as pool:
            for f in [pool.submit(self.one) for _ in range(total)]:
                f.result()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--daemon", required=True)
    ap.add_argument("--planner", default="cascade")
    ap.add_argument("--plans", type=int, default=1000)
    ap.add_argument("--in-flight", type=int, default=4)
    ap.add_argument("--flood", type=int, default=50)
    ap.add_argument("--floods", type=int, default=5)
    ap.add_argument("--budget-s", type=float, default=2.0)
    ap.add_argument("--tree", action="store_true", help="ask for the search tree with every plan")
    ap.add_argument("--planner-threads", type=int, default=2)
    ap.add_argument("--probe-trim", action="store_true",
                    help="diagnosis: at the end call malloc_trim(0) in the daemon (gdb) and print the RSS "
                         "after it: what glibc keeps free but mapped vs what is live")
    ap.add_argument("--json")
    args = ap.parse_args()

    tmp = tempfile.mkdtemp(prefix="dockpilot-rss-")
    proc = None
    try:
        cfg = daemon_config(tmp, OPERATOR, VIEWER, planner={"threads": args.planner_threads})
        log = open(os.path.join(tmp, "daemon.log"), "w")
        proc, port = start_daemon(args.daemon, tmp, cfg, log)
        api = Api("127.0.0.1", port, OPERATOR)
        sid = api.expect(201, "POST", "/api/v1/scenarios", SCENARIO)["id"]
        load = Load(port, sid, args)
        figures = [("fresh", 0, rss_kib(proc.pid))]

        def step(name, total, in_flight):
            t0 = time.monotonic()
            load.run(total, in_flight)
            figures.append((name, load.n, rss_kib(proc.pid)))
            anon, file = rss_parts(proc.pid)
            print(f"{name:>10}: {load.n:5d} plans requested, RSS {figures[-1][2] / 1024:7.1f} MiB "
                  f"(anon {anon / 1024:.1f}, file {file / 1024:.1f}; {time.monotonic() - t0:.0f} s; "
                  f"refused so far {load.refused})", flush=True)

        print(f"{'fresh':>10}:     0 plans requested, RSS {figures[0][2] / 1024:7.1f} MiB", flush=True)
        step("flood 1", args.flood, args.flood)
        step(f"+{args.plans}", args.plans, args.in_flight)
        for k in range(2, args.floods + 1):
            step(f"flood {k}", args.flood, args.flood)
        if args.probe_trim:
            g = subprocess.run(["gdb", "-p", str(proc.pid), "-batch", "-ex", "call (void) malloc_stats()",
                                "-ex", "call (int) malloc_trim(0)", "-ex", "call (void) malloc_stats()"],
                               capture_output=True, text=True, check=False)
            print("gdb:", " | ".join(l for l in g.stdout.splitlines() if l.startswith("$")) or g.stderr[-300:])
            print(f"after malloc_trim(0): RSS {rss_kib(proc.pid) / 1024:7.1f} MiB (diagnosis only)")
            log.flush()
            stats = [l for l in open(os.path.join(tmp, "daemon.log")) if "bytes" in l or "Arena" in l]
            print("malloc_stats (before, then after the trim):\n" + "".join(stats[-40:]))
            maps, cur = [], None
            for line in open(f"/proc/{proc.pid}/smaps"):
                f = line.split()
                if "-" in f[0] and not f[0].endswith(":"):
                    cur = [line.strip(), 0]
                    maps.append(cur)
                elif f[0] == "Rss:":
                    cur[1] = int(f[1])
            maps.sort(key=lambda m: -m[1])
            print("largest resident mappings [KiB]:\n" + "\n".join(f"{r:8d} {m}" for m, r in maps[:12]))
        ref = figures[1][2]
        worst = max(abs(f[2] - ref) / ref for f in figures[1:])
        print(f"outcomes {load.outcomes}, refused {load.refused}; largest deviation from flood 1: "
              f"{worst * 100:.1f} % ({'within' if worst <= 0.2 else 'BEYOND'} 20 %)")
        if args.json:
            with open(args.json, "w") as f:
                json.dump({"planner": args.planner, "budget_s": args.budget_s, "tree": args.tree,
                           "figures": [{"step": s, "plans": n, "rss_kib": r} for s, n, r in figures],
                           "outcomes": load.outcomes, "refused": load.refused,
                           "max_deviation_from_flood_1": worst}, f, indent=2)
        return 0 if worst <= 0.2 else 1
    finally:
        if proc is not None:
            proc.terminate()
            proc.wait(30)
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
