#!/usr/bin/env bash
# Everything kfgrade needs on a fresh Debian 12 machine: the C++ toolchain, GLM,
# OSMesa, freeglut, Xvfb, bubblewrap, chromium and a Japanese font (the browser test and
# its screenshots), TeX with Japanese (upLaTeX and LuaLaTeX: the test that compiles a report
# with `kfgrade changes`' listings) and poppler-utils (its pdftotext reads that report back),
# PostgreSQL (the shared queue's tests start throwaway clusters of their own), npm (the
# report's 3D view), the real VPL jail (built from ci/vendor/ with autotools and OpenSSL; the
# tests start it), Java 17 and Maven (JPlag, the class summary's near-identical check, built
# into the venv by ci/install-jplag.sh), and a .venv with the package and its tests.
# Safe to run again. The Dockerfile runs this same script.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(g++ make cmake binutils libglm-dev libosmesa6-dev libglu1-mesa-dev freeglut3-dev
          xvfb x11-apps bubblewrap libseccomp-dev python3 python3-venv chromium fonts-ipafont-gothic
          texlive-lang-japanese texlive-latex-recommended texlive-latex-extra texlive-luatex poppler-utils postgresql
          autoconf automake libssl-dev nginx-light openjdk-17-jre-headless openjdk-17-jdk-headless maven)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# npm, for the report's 3D view (three.js and esbuild, at the versions of viewer/package-lock.json,
# into viewer/node_modules, never into the repository): Debian's, where none is installed.
if ! command -v npm > /dev/null; then
  $([ "$(id -u)" -eq 0 ] || echo sudo) apt-get update -q
  DEBIAN_FRONTEND=noninteractive $([ "$(id -u)" -eq 0 ] || echo sudo) apt-get install -y -q --no-install-recommends nodejs npm
fi
(cd viewer && npm ci --no-audit --no-fund --loglevel=error && npm run --silent build > /dev/null)

ci/build-vpl-jail.sh

# /usr/bin/python3, not a python3 on PATH that may live under /root: the venv must run
# for every user (VPL runs kfgrade as an unprivileged prisoner, tests as nobody too).
python=${PYTHON:-/usr/bin/python3}
[ -x .venv/bin/python ] || "$python" -m venv .venv
.venv/bin/pip install -q --upgrade pip
.venv/bin/pip install -q -c ci/constraints.txt -e ".[test]"
ci/install-jplag.sh
# What every grading shares, built now (as a jail server's install does): as root into
# /var/cache/kfgrade, which other users read but cannot change.
.venv/bin/kfgrade cache --build > /dev/null
echo "kfgrade is set up: .venv/bin/kfgrade"
