# The grader and service image. Build from the project's root:
#   docker build -f docker/Dockerfile -t kfgrade .
# It runs ci/setup.sh, the very set-up script CI runs, then serves as a non-root user.
# bubblewrap needs user namespaces and a fresh /proc inside the container: see
# docker/README.md for the three security options (compose.yaml sets them).
FROM debian:12

ENV DEBIAN_FRONTEND=noninteractive
RUN apt-get update -q \
 && apt-get install -y -q --no-install-recommends ca-certificates \
 && rm -rf /var/lib/apt/lists/*
RUN useradd --create-home --uid 10001 --shell /usr/sbin/nologin kfgrade

WORKDIR /opt/kfgrade
COPY pyproject.toml README.md ./
COPY ci ./ci
COPY grader ./grader
COPY reference ./reference
COPY student_template ./student_template
COPY viewer/package.json viewer/package-lock.json ./viewer/
COPY viewer/src ./viewer/src
RUN KFGRADE_SKIP_VPL_JAIL=1 ci/setup.sh \
 && rm -rf /var/lib/apt/lists/* /root/.cache \
 && mkdir -p /var/lib/kfgrade \
 && chown -R kfgrade:kfgrade /opt/kfgrade /var/lib/kfgrade

USER kfgrade
ENV KFGRADE_DATA=/var/lib/kfgrade \
    KFGRADE_CACHE=/home/kfgrade/.cache/kfgrade
VOLUME ["/var/lib/kfgrade"]
EXPOSE 8000
HEALTHCHECK --interval=30s --timeout=5s --start-period=120s \
  CMD ["/opt/kfgrade/.venv/bin/python", "-c", "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/api/health', timeout=4)"]
CMD ["/opt/kfgrade/.venv/bin/kfgrade", "serve", "--host", "0.0.0.0", "--port", "8000"]
