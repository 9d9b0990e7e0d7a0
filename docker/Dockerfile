# DockPilot daemon image. Thin on purpose: it runs the same bootstrap and build scripts as CI.
FROM debian:12
WORKDIR /opt/dockpilot
COPY . .
RUN ./tools/bootstrap.sh && TARGETS="dockpilotd dockpilot dockpilot-trucksim" ./tools/build.sh \
    && rm -rf /var/lib/apt/lists/*
EXPOSE 8080
CMD ["./build/server/daemon/dockpilotd", "--config", "config/dockpilotd.example.json", \
     "--listen", "0.0.0.0:8080", "--db", "/var/lib/dockpilot/dockpilot.db"]
