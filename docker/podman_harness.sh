#!/usr/bin/env bash
# The containerised harness with podman (docs/docker.md), for machines without a Docker engine
# and without an image registry: builds the runtime and harness images of docker/Dockerfile on a
# Debian 12 base made with debootstrap, starts dockpilotd in the runtime container and runs the
# harness container against it until the truck parked. Exit status: the harness's.
#   docker/podman_harness.sh            # PORT=18080 BASE=localhost/debian:12 by default
#   RT_LIMITS="--ulimit memlock=-1:-1 --ulimit rtprio=20:20" docker/podman_harness.sh
#   docker/podman_harness.sh --prebuilt # the package built on the host (packaging/build_deb.sh,
#                                       # with ccache) instead of the image's build stage
# Not part of ctest or CI: the image build compiles the project without ccache (tens of minutes).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PORT="${PORT:-18080}"
BASE="${BASE:-localhost/debian:12}"
IMAGE="${IMAGE:-localhost/dockpilot:latest}"
HARNESS_IMAGE="${HARNESS_IMAGE:-localhost/dockpilot-harness:latest}"
NAME="dockpilotd-harness-$$"
# Token of the packaged /etc/dockpilot/dockpilotd.json (from config/dockpilotd.example.json).
TOKEN="${DOCKPILOT_TOKEN:-local-operator-token-change-me}"
PODMAN=(podman --runtime runc)
# runc on this kind of machine refuses the default rlimits podman asks for; host networking
# because there is no CNI/netavark bridge set up.
LIMITS=(--network host --ulimit nofile=1024:1024 --ulimit nproc=1024:1024)

stamp() { date -u +%H:%M:%S; }
if ! "${PODMAN[@]}" image exists "$BASE"; then
  rootfs="$(mktemp -d /var/tmp/dockpilot-rootfs.XXXXXX)"
  echo "$(stamp) base image: debootstrap --variant=minbase bookworm"
  nice -n 10 debootstrap --variant=minbase bookworm "$rootfs" http://deb.debian.org/debian >/dev/null
  tar -C "$rootfs" -c . | "${PODMAN[@]}" import - "$BASE"
  rm -rf "$rootfs"
fi

STAGE=build
if [[ "${1:-}" == --prebuilt ]]; then
  STAGE=prebuilt
  tp=$(date +%s)
  echo "$(stamp) building the package on the host: packaging/build_deb.sh -DDOCKPILOT_WITH_OMPL=OFF"
  nice -n 10 "$ROOT/packaging/build_deb.sh" -DDOCKPILOT_WITH_OMPL=OFF >/dev/null
  rm -f "$ROOT"/packaging/prebuilt/*.deb
  cp "${BUILD_DIR:-$ROOT/build-deb}"/dockpilot_*.deb "$ROOT/packaging/prebuilt/"
  echo "host package build: $(($(date +%s) - tp)) s"
fi
t0=$(date +%s)
echo "$(stamp) building $IMAGE (package from stage $STAGE, then dpkg -i in the runtime stage)"
nice -n 10 "${PODMAN[@]}" build "${LIMITS[@]}" --build-arg BASE="$BASE" \
  --build-arg PACKAGE_STAGE="$STAGE" -f "$ROOT/docker/Dockerfile" --target runtime -t "$IMAGE" "$ROOT"
t1=$(date +%s)
echo "$(stamp) building $HARNESS_IMAGE"
nice -n 10 "${PODMAN[@]}" build "${LIMITS[@]}" --build-arg BASE="$BASE" -f "$ROOT/docker/Dockerfile" \
  --target harness -t "$HARNESS_IMAGE" "$ROOT"
t2=$(date +%s)
echo "image build: runtime $((t1 - t0)) s, harness $((t2 - t1)) s"
"${PODMAN[@]}" image ls --format '{{.Repository}}:{{.Tag}} {{.Size}}' | grep dockpilot || true

cleanup() { "${PODMAN[@]}" rm -f "$NAME" >/dev/null 2>&1 || true; }
trap cleanup EXIT
# Loopback on the host network, so plain HTTP needs no --allow-insecure. RT_LIMITS: the real-time
# limits of the systemd unit (packaging/dockpilotd.service.in) as container ulimits, where the
# host's hard limits allow them (not on the development machine: memlock 8 MiB, rtprio 0; the
# daemon then warns that memory is not locked and runs at normal priority).
# shellcheck disable=SC2086
"${PODMAN[@]}" run -d --name "$NAME" "${LIMITS[@]}" ${RT_LIMITS:-} "$IMAGE" dockpilotd --config /etc/dockpilot/dockpilotd.json --listen "127.0.0.1:$PORT" \
  --db /var/lib/dockpilot/dockpilot.db >/dev/null
echo "$(stamp) daemon container $NAME on 127.0.0.1:$PORT as $("${PODMAN[@]}" exec "$NAME" id -un)"
# Healthy as docker/compose.yaml's healthcheck tells it (bash /dev/tcp inside the container).
for _ in $(seq 150); do
  if "${PODMAN[@]}" exec "$NAME" bash -c "exec 3<>/dev/tcp/127.0.0.1/$PORT && printf 'GET /api/v1/health HTTP/1.0\r\n\r\n' >&3 && head -1 <&3 | grep -q ' 200 '" 2>/dev/null; then
    break
  fi
  sleep 0.2
done
echo "$(stamp) daemon healthy"
t3=$(date +%s)
rc=0
"${PODMAN[@]}" run --rm "${LIMITS[@]}" -e DOCKPILOT_TOKEN="$TOKEN" "$HARNESS_IMAGE" \
  --url "http://127.0.0.1:$PORT" || rc=$?
t4=$(date +%s)
echo "harness: exit $rc after $((t4 - t3)) s"
echo "--- daemon log (last 15 lines)"
"${PODMAN[@]}" logs "$NAME" 2>&1 | tail -15
exit "$rc"
