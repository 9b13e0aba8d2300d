# docker compose -f docker/compose.yaml up -d   (from the project's root)
# The instructor token comes from the environment (or .env beside this file):
#   KFGRADE_INSTRUCTOR_TOKEN=... docker compose -f docker/compose.yaml up -d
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

volumes:
  kfgrade-data:
