# DockPilot images (docs/docker.md), three stages:
#   build    compilers and -dev packages (build-deps); builds the Debian package
#            (packaging/build_deb.sh)
#   runtime  (default) Debian + the package installed with dpkg -i and its runtime libraries
#            only; dockpilotd as the unprivileged dockpilot user
#   harness  python3 + tools/harness: drives a scenario through a daemon's API to a parked run
# The base image is an argument: Docker elsewhere pulls debian:12; docker/podman_harness.sh builds
# with BASE=localhost/debian:12 imported from debootstrap (no image registry on that machine).
#   docker build -f docker/Dockerfile -t dockpilot:latest .
#   docker build -f docker/Dockerfile --target harness -t dockpilot-harness:latest .
ARG BASE=debian:12
ARG PACKAGE_STAGE=build

# The build tools alone, a layer of its own (reused while only the sources change).
FROM ${BASE} AS build-deps
ARG DEBIAN_FRONTEND=noninteractive
# The OMPL peers only serve `dockpilot bench plan|clrrt` comparisons; the image leaves them out
# (no libompl and its Boost libraries at run time). --build-arg WITH_OMPL=ON puts them back.
ARG WITH_OMPL=OFF
RUN apt-get update && apt-get install -y --no-install-recommends \
      cmake ninja-build g++ pkg-config dpkg-dev file ca-certificates \
      libeigen3-dev nlohmann-json3-dev libspdlog-dev libsqlite3-dev libsqlitecpp-dev \
      libvalijson-dev libboost-dev libssl-dev nodejs npm \
      $( [ "$WITH_OMPL" = ON ] && echo libompl-dev ) \
    && rm -rf /var/lib/apt/lists/*

FROM build-deps AS build
ARG WITH_OMPL=OFF
WORKDIR /src
COPY . .
RUN BUILD_DIR=/src/build-deb ./packaging/build_deb.sh -DDOCKPILOT_WITH_OMPL=${WITH_OMPL} \
    && cp build-deb/dockpilot_*.deb /dockpilot.deb

# A package built elsewhere instead (--build-arg PACKAGE_STAGE=prebuilt): the .deb of
# packaging/build_deb.sh copied into packaging/prebuilt/ (docker/podman_harness.sh --prebuilt).
FROM ${BASE} AS prebuilt
COPY packaging/prebuilt/ /prebuilt/
# Not failing without one: builders that build every stage (Docker's legacy builder) pass here.
RUN cp /prebuilt/dockpilot_*.deb /dockpilot.deb 2>/dev/null || echo "no prebuilt package"

FROM ${PACKAGE_STAGE} AS package

FROM ${BASE} AS runtime
ARG DEBIAN_FRONTEND=noninteractive
COPY --from=package /dockpilot.deb /tmp/dockpilot.deb
# dpkg -i as on any Debian machine; it stops at the missing runtime libraries, which apt-get -f
# then installs (the package's Depends, from dpkg-shlibdeps), and postinst creates the user.
RUN apt-get update \
    && (dpkg -i /tmp/dockpilot.deb || apt-get install -y -f --no-install-recommends) \
    && dpkg -s dockpilot >/dev/null && id dockpilot \
    && rm -rf /var/lib/apt/lists/* /tmp/dockpilot.deb
USER dockpilot
WORKDIR /var/lib/dockpilot
EXPOSE 8080
# Plain HTTP on the container's interface needs saying so (--allow-insecure, docs/daemon.md
# "Security on a depot network"): the port is published by the container runtime. On a depot
# network mount a configuration with http/tls (certificate and key) over
# /etc/dockpilot/dockpilotd.json, and tokens of the depot's own.
CMD ["dockpilotd", "--config", "/etc/dockpilot/dockpilotd.json", "--listen", "0.0.0.0:8080", \
     "--db", "/var/lib/dockpilot/dockpilot.db", "--allow-insecure"]

FROM ${BASE} AS harness
ARG DEBIAN_FRONTEND=noninteractive
RUN apt-get update && apt-get install -y --no-install-recommends python3 \
    && rm -rf /var/lib/apt/lists/* && useradd --system --no-create-home harness
COPY tools/harness /opt/dockpilot/harness
USER harness
ENTRYPOINT ["python3", "/opt/dockpilot/harness/drive_scenario.py"]
CMD ["--url", "http://dockpilotd:8080"]

# The default image is the runtime (a plain `docker build` without --target).
FROM runtime
