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
  # `dockpilot bench park` shards (docs/bench_park.md); profile "bench", so `up` leaves it out.
  # Compose has no indexed replicas: run one container per shard, then merge:
  #   for k in 0 1 2 3; do SHARD=$k/4 docker compose -f docker/compose.yaml --profile bench \
  #     run -d --rm bench-park; done   # wait for them, then:
  #   docker compose -f docker/compose.yaml --profile bench run --rm --entrypoint \
  #     ./build/tools/cli/dockpilot bench-park bench park --merge /results/shard-0_4.json \
  #     /results/shard-1_4.json /results/shard-2_4.json /results/shard-3_4.json \
  #     --json /results/bench_park.json --markdown /results/bench_park.md
  bench-park:
    image: dockpilot:latest
    profiles: ["bench"]
    environment:
      SHARD: ${SHARD:-0/1}
      BENCH_ARGS: ${BENCH_ARGS:---runs 3}
    volumes: ["bench-park-results:/results"]
    entrypoint: ["sh", "-c"]
    command:
      - >-
        ./build/tools/cli/dockpilot bench park $$BENCH_ARGS --shard "$$SHARD"
        --json "/results/shard-$$(echo $$SHARD | tr / _).json"
volumes:
  dockpilot-data: {}
  bench-park-results: {}
