# The daemon with its in-process simulated truck. Cannot be built on the development machine (no
# Docker engine); the image only wraps the scripts CI runs. A harness service that drives a
# scenario through the API is still to come (issue 6).
services:
  dockpilotd:
    build: {context: .., dockerfile: docker/Dockerfile}
    ports: ["8080:8080"]
    volumes: ["dockpilot-data:/var/lib/dockpilot"]
volumes:
  dockpilot-data: {}
