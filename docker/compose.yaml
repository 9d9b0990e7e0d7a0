# The daemon with its in-process simulated truck, and a test harness that drives a scenario
# through the API (create scenario -> plan -> run -> watch telemetry until parked -> read the run
# back). Images of docker/Dockerfile: dockpilot (the runtime stage: the Debian package, run as
# the dockpilot user) and dockpilot-harness (python3 + tools/harness/drive_scenario.py, which CI
# also runs as the ctest test harness_drive_scenario). Without a Docker engine,
# docker/podman_harness.sh does the same with podman (docs/docker.md).
#   docker compose -f docker/compose.yaml up --build --exit-code-from harness
services:
  dockpilotd:
    build: {context: .., dockerfile: docker/Dockerfile}
    image: dockpilot:latest
    ports: ["8080:8080"]
    volumes: ["dockpilot-data:/var/lib/dockpilot"]
    # The runtime image has no curl or python: bash's /dev/tcp asks /api/v1/health.
    healthcheck:
      test: ["CMD", "bash", "-c",
             "exec 3<>/dev/tcp/127.0.0.1/8080 && printf 'GET /api/v1/health HTTP/1.0\\r\\n\\r\\n' >&3 && head -1 <&3 | grep -q ' 200 '"]
      interval: 2s
      retries: 30
  harness:
    build: {context: .., dockerfile: docker/Dockerfile, target: harness}
    image: dockpilot-harness:latest
    depends_on:
      dockpilotd: {condition: service_healthy}
    # The operator token of config/dockpilotd.example.json (change both together).
    environment: {DOCKPILOT_TOKEN: local-operator-token-change-me}
    command: ["--url", "http://dockpilotd:8080"]
  # `dockpilot bench park` shards (docs/bench_park.md); profile "bench", so `up` leaves it out.
  # Compose has no indexed replicas: run one container per shard, then merge:
  #   for k in 0 1 2 3; do SHARD=$k/4 docker compose -f docker/compose.yaml --profile bench \
  #     run -d --rm bench-park; done   # wait for them, then:
  #   docker compose -f docker/compose.yaml --profile bench run --rm --entrypoint \
  #     dockpilot bench-park bench park --merge /results/shard-0_4.json \
  #     /results/shard-1_4.json /results/shard-2_4.json /results/shard-3_4.json \
  #     --json /results/bench_park.json --markdown /results/bench_park.md
  bench-park:
    image: dockpilot:latest
    profiles: ["bench"]
    user: root  # the results volume is created root-owned; the image's user is dockpilot
    environment:
      SHARD: ${SHARD:-0/1}
      BENCH_ARGS: ${BENCH_ARGS:---runs 3}
    volumes: ["bench-park-results:/results"]
    entrypoint: ["sh", "-c"]
    command:
      - >-
        dockpilot bench park $$BENCH_ARGS --shard "$$SHARD"
        --json "/results/shard-$$(echo $$SHARD | tr / _).json"
volumes:
  dockpilot-data: {}
  bench-park-results: {}
