"""The image's files, checked statically: there is no Docker engine here to build them."""

from __future__ import annotations

import fnmatch
import json
import re
import shlex

import yaml

from conftest import PROJECT

DOCKERFILE = PROJECT / "docker" / "Dockerfile"
COMPOSE = PROJECT / "docker" / "compose.yaml"


def instructions() -> list[tuple[str, str]]:
    """(INSTRUCTION, arguments), continuation lines joined, comments dropped."""
    text = re.sub(r"\\\n", " ", DOCKERFILE.read_text(encoding="utf-8"))
    out = []
    for line in text.splitlines():
        line = line.strip()
        if line and not line.startswith("#"):
            word, _, rest = line.partition(" ")
            out.append((word.upper(), rest.strip()))
    return out


def ignored(path: str) -> bool:
    patterns = [p.strip() for p in (PROJECT / ".dockerignore").read_text().splitlines() if p.strip()]
    return any(fnmatch.fnmatch(path, p) or path.startswith(p.rstrip("/") + "/") for p in patterns)


def test_the_image_runs_the_very_setup_script_ci_runs():
    runs = [args for word, args in instructions() if word == "RUN"]
    assert any(re.search(r"(^|&&\s*|\s)ci/setup\.sh(\s|$)", r) for r in runs)
    assert "ci/setup.sh" in (PROJECT / "ci" / "test.sh").read_text()
    assert "ci/test.sh" in (PROJECT / ".ci" / "run").read_text()
    assert instructions()[0] == ("FROM", "debian:12"), "the Debian release ci/setup.sh is written for"


def test_every_copy_source_exists_and_is_in_the_build_context():
    copies = [shlex.split(args) for word, args in instructions() if word == "COPY"]
    assert copies
    sources = []
    for words in copies:
        sources += [w for w in words[:-1] if not w.startswith("--")]
    for source in sources:
        assert (PROJECT / source).exists(), source
        assert not ignored(source), f"{source} is excluded by .dockerignore"
    # what the grader reads at run time, and what ci/setup.sh installs from
    for needed in ("grader", "reference", "student_template", "ci", "pyproject.toml"):
        assert needed in sources, needed


def test_it_serves_as_a_user_that_is_not_root():
    steps = instructions()
    users = [i for i, (word, _) in enumerate(steps) if word == "USER"]
    assert users, "no USER: the service would run as root"
    user = steps[users[-1]][1]
    assert user not in ("root", "0") and not user.startswith("0:")
    cmd_index = max(i for i, (word, _) in enumerate(steps) if word == "CMD")
    assert users[-1] < cmd_index
    assert re.search(rf"useradd .*\b{re.escape(user)}\b", " ".join(a for w, a in steps if w == "RUN"))
    cmd = json.loads(steps[cmd_index][1])
    assert cmd[0].endswith("/kfgrade") and cmd[1] == "serve"
    assert cmd[cmd.index("--host") + 1] == "0.0.0.0"
    exposed = [a for w, a in steps if w == "EXPOSE"]
    assert exposed == [cmd[cmd.index("--port") + 1]]


def test_compose_builds_this_dockerfile_with_what_bubblewrap_needs():
    compose = yaml.safe_load(COMPOSE.read_text(encoding="utf-8"))
    service = compose["services"]["kfgrade"]
    context = (COMPOSE.parent / service["build"]["context"]).resolve()
    assert (context / service["build"]["dockerfile"]).resolve() == DOCKERFILE.resolve()
    assert set(service["security_opt"]) >= {"seccomp=unconfined", "systempaths=unconfined", "apparmor=unconfined"}
    assert "privileged" not in service and "cap_add" not in service
    env = dict(a.split("=", 1) for w, a in instructions() if w == "ENV" for a in shlex.split(a))
    assert any(v.endswith(":" + env["KFGRADE_DATA"]) for v in service["volumes"])
    assert any(str(p).endswith(":8000") for p in service["ports"])
    assert "KFGRADE_INSTRUCTOR_TOKEN" in service["environment"]


def test_the_scale_out_profile_is_one_queue_a_front_end_and_grading_nodes():
    """docker compose --profile scale-out: PostgreSQL, a front end that grades nothing, and
    grading nodes (scaled with --scale worker=N) on the same queue, with bubblewrap's needs."""
    compose = yaml.safe_load(COMPOSE.read_text(encoding="utf-8"))
    services = compose["services"]
    scale_out = {name for name, s in services.items() if "scale-out" in s.get("profiles", [])}
    assert scale_out == {"postgres", "balancer", "frontend", "worker"} and "profiles" not in services["kfgrade"]
    front, worker = services["frontend"]["command"], services["worker"]["command"]
    cmd = json.loads([a for w, a in instructions() if w == "CMD"][-1])
    assert front[0] == worker[0] == cmd[0]  # the image's own kfgrade
    assert front[1] == "serve" and front[front.index("--workers") + 1] == "0"
    assert worker[1] == "worker"
    queue = front[front.index("--queue") + 1]
    assert queue.startswith("postgresql://") and worker[worker.index("--queue") + 1] == queue
    assert "@postgres:5432/" in queue and services["postgres"]["image"].startswith("postgres:")
    assert set(services["worker"]["security_opt"]) >= {"seccomp=unconfined", "systempaths=unconfined"}
    assert "ports" not in services["worker"]
    for name in ("frontend", "worker"):
        assert services[name]["depends_on"]["postgres"]["condition"] == "service_healthy"


def test_in_the_scale_out_profile_one_balancer_publishes_the_port_and_front_ends_need_no_sandbox():
    """The balancer (docker/nginx.conf, which tests/test_scale_out.py runs) is the only published
    port of the profile; a front end grades nothing, so it has none of the sandbox's options
    and believes X-Forwarded-For (the balancer's); a grading node serves no HTTP, and its
    health check is its own: the file it touches."""
    compose = yaml.safe_load(COMPOSE.read_text(encoding="utf-8"))
    services = compose["services"]
    scale_out = {name: s for name, s in services.items() if "scale-out" in s.get("profiles", [])}
    assert [name for name, s in scale_out.items() if "ports" in s] == ["balancer"]
    balancer = scale_out["balancer"]
    assert balancer["image"].startswith("nginx:") and "./nginx.conf:/etc/nginx/nginx.conf:ro" in balancer["volumes"]
    assert any(str(p).endswith(":8000") for p in balancer["ports"])
    front = scale_out["frontend"]
    assert "security_opt" not in front and front["command"][front["command"].index("--workers") + 1] == "0"
    assert "--forwarded-allow-ips" in front["command"]
    worker = scale_out["worker"]
    check = " ".join(worker["healthcheck"]["test"])
    alive = worker["command"][worker["command"].index("--alive-file") + 1]
    assert alive in check and not any(w in check for w in ("http", "8000", "urlopen", "curl"))
    nginx = (COMPOSE.parent / "nginx.conf").read_text(encoding="utf-8")
    for directive in ("client_header_timeout 10s;", "client_body_timeout 60s;", "limit_conn per_client 64;",
                      "proxy_set_header X-Forwarded-For $remote_addr;", "server frontend:8000"):
        assert directive in nginx, directive
