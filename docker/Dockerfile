# DockPilot daemon image. Thin on purpose: it runs the same bootstrap and build scripts as CI.
FROM debian:12
WORKDIR /opt/dockpilot
COPY . .
RUN ./tools/bootstrap.sh && TARGETS="dockpilotd dockpilot dockpilot-trucksim" ./tools/build.sh \
    && rm -rf /var/lib/apt/lists/*
EXPOSE 8080
# Plain HTTP on the container's interface needs saying so (--allow-insecure, docs/daemon.md
# "Security on a depot network"): the port is published by the container runtime. On a depot
# network mount a configuration with http/tls (certificate and key) instead.
CMD ["./build/server/daemon/dockpilotd", "--config", "config/dockpilotd.example.json", \
     "--listen", "0.0.0.0:8080", "--db", "/var/lib/dockpilot/dockpilot.db", "--allow-insecure"]
