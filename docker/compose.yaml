# The daemon with its in-process simulated truck, and a test harness that drives a scenario
# through the API (create scenario -> plan -> run -> watch telemetry until parked -> read the run
# back). Cannot be built on the development machine (no Docker engine); both services only wrap
# scripts CI runs: the image is tools/bootstrap.sh + tools/build.sh, and the harness is
# tools/harness/drive_scenario.py, which CI runs as the ctest test harness_drive_scenario.
#   docker compose -f docker/compose.yaml up --build --exit-code-from harness
services:
  dockpilotd:
    build: {context: .., dockerfile: docker/Dockerfile}
    image: dockpilot:latest
    ports: ["8080:8080"]
    volumes: ["dockpilot-data:/var/lib/dockpilot"]
    healthcheck:
      test: ["CMD", "python3", "-c",
             "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8080/api/v1/health')"]
      interval: 2s
      retries: 30
  harness:
    image: dockpilot:latest
    depends_on:
      dockpilotd: {condition: service_healthy}
    # The operator token of config/dockpilotd.example.json (change both together).
    environment: {DOCKPILOT_TOKEN: local-operator-token-change-me}
    command: ["python3", "tools/harness/drive_scenario.py", "--url", "http://dockpilotd:8080"]
volumes:
  dockpilot-data: {}
