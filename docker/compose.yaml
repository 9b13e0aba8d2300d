# docker compose -f docker/compose.yaml up -d   (from the project's root)
# The instructor token comes from the environment (or .env beside this file):
#   KFGRADE_INSTRUCTOR_TOKEN=... docker compose -f docker/compose.yaml up -d
# Past one machine (the "scale-out" profile): PostgreSQL, a load balancer (nginx, the one
# published port), N front ends and M grading nodes:
#   KFGRADE_INSTRUCTOR_TOKEN=... docker compose -f docker/compose.yaml --profile scale-out up -d \
#       --scale frontend=2 --scale worker=4 postgres balancer frontend worker
services:
  kfgrade:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: kfgrade:latest
    ports:
      - "8000:8000"
    environment:
      KFGRADE_INSTRUCTOR_TOKEN: ${KFGRADE_INSTRUCTOR_TOKEN:?set an instructor token}
    volumes:
      - kfgrade-data:/var/lib/kfgrade
    # bubblewrap confines each submission with user, pid, mount and network namespaces.
    # Docker's default seccomp profile forbids creating them, and Docker masks parts of
    # /proc, which stops a fresh /proc being mounted for the sandbox. See docker/README.md.
    security_opt:
      - seccomp=unconfined
      - apparmor=unconfined
      - systempaths=unconfined
    # Inside the image kfgrade is not root, so it has no prisoner uids to count a
    # submission's processes by: the container's own limits bound a fork bomb.
    pids_limit: 1024
    mem_limit: 8g
    restart: unless-stopped
    stop_grace_period: 40s

  # --- the scale-out profile: one shared queue in PostgreSQL -------------------------
  postgres:
    profiles: ["scale-out"]
    image: postgres:15
    environment:
      POSTGRES_USER: kfgrade
      POSTGRES_PASSWORD: ${KFGRADE_DB_PASSWORD:-kfgrade}
      POSTGRES_DB: kfgrade
    volumes:
      - kfgrade-queue:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U kfgrade"]
      interval: 2s
      retries: 30
    restart: unless-stopped

  # The load balancer: the one published port, in front of every front end (docker/nginx.conf:
  # header and body timeouts, 64 connections a client, the client's address passed on).
  balancer:
    profiles: ["scale-out"]
    image: nginx:1.22
    volumes:
      - ./nginx.conf:/etc/nginx/nginx.conf:ro
    ports:
      - "8000:8000"
    depends_on:
      - frontend
    restart: unless-stopped

  # A front end: the pages and the API, no grading, so no sandbox (none of its security
  # options); reached through the balancer only, whose X-Forwarded-For it believes.
  frontend:
    profiles: ["scale-out"]
    image: kfgrade:latest
    build:
      context: ..
      dockerfile: docker/Dockerfile
    command: ["/opt/kfgrade/.venv/bin/kfgrade", "serve", "--host", "0.0.0.0", "--port", "8000",
              "--queue", "postgresql://kfgrade:${KFGRADE_DB_PASSWORD:-kfgrade}@postgres:5432/kfgrade",
              "--workers", "0", "--forwarded-allow-ips", "*"]
    environment:
      KFGRADE_INSTRUCTOR_TOKEN: ${KFGRADE_INSTRUCTOR_TOKEN:?set an instructor token}
    depends_on:
      postgres:
        condition: service_healthy
    restart: unless-stopped

  # A grading node: `docker compose ... up --scale worker=N`, one job a core of its machine.
  worker:
    profiles: ["scale-out"]
    image: kfgrade:latest
    command: ["/opt/kfgrade/.venv/bin/kfgrade", "worker", "--jobs", "2",
              "--queue", "postgresql://kfgrade:${KFGRADE_DB_PASSWORD:-kfgrade}@postgres:5432/kfgrade",
              "--alive-file", "/tmp/kfgrade-node-alive"]
    # a node serves no HTTP: healthy while its alive file is fresh (touched every 5 s)
    healthcheck:
      test: ["CMD", "/opt/kfgrade/.venv/bin/python", "-c",
             "import os, sys, time; sys.exit(time.time() - os.stat('/tmp/kfgrade-node-alive').st_mtime > 30)"]
      interval: 30s
      timeout: 5s
      start_period: 120s
    depends_on:
      postgres:
        condition: service_healthy
    security_opt:
      - seccomp=unconfined
      - apparmor=unconfined
      - systempaths=unconfined
    pids_limit: 1024
    mem_limit: 8g
    restart: unless-stopped
    stop_grace_period: 40s

volumes:
  kfgrade-data:
  kfgrade-queue:
