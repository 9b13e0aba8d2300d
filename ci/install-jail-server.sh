#!/usr/bin/env bash
# Installs kfgrade for production on a Moodle VPL jail server (Debian 12, Ubuntu 24.04),
# from this source folder: the runtime packages only (no browser, no test tools), a
# virtual environment of the system's Python in /opt/kfgrade/venv (prisoners can run it:
# never a Python under /root), kfgrade on PATH, the shared cache built (read by every
# prisoner, writable by root only), and a check that bubblewrap runs for a user who is
# not root. Safe to run again (after an update of this folder, too).
#
#   sudo ci/install-jail-server.sh        # KFGRADE_PREFIX=/opt/kfgrade by default
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
prefix=${KFGRADE_PREFIX:-/opt/kfgrade}
bin_dir=${KFGRADE_BIN_DIR:-/usr/local/bin}
[ "$(id -u)" -eq 0 ] || { echo "install-jail-server.sh: run it as root (sudo)" >&2; exit 2; }

packages=(g++ binutils libglm-dev libosmesa6-dev libglu1-mesa-dev freeglut3-dev bubblewrap libseccomp-dev
          python3 python3-venv util-linux)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  apt-get update -q
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

[ -x "$prefix/venv/bin/python" ] || /usr/bin/python3 -m venv "$prefix/venv"
"$prefix/venv/bin/pip" install -q --upgrade pip
"$prefix/venv/bin/pip" install -q --upgrade -c "$src/ci/constraints.txt" "$src"
chmod -R a+rX "$prefix"
ln -sf "$prefix/venv/bin/kfgrade" "$bin_dir/kfgrade"
"$bin_dir/kfgrade" cache --build

# bubblewrap needs unprivileged user namespaces, as VPL's prisoners are not root.
if setpriv --reuid=65534 --regid=65534 --clear-groups -- bwrap --unshare-all --ro-bind / / true 2>/dev/null; then
  echo "kfgrade is installed: $bin_dir/kfgrade (bubblewrap works for users who are not root)"
else
  echo "kfgrade is installed, but bubblewrap cannot run for users who are not root, and kfgrade" >&2
  echo "refuses to grade without it. Allow unprivileged user namespaces (see GUIDE.md, 1):" >&2
  echo "  Debian 12:    sysctl -w kernel.unprivileged_userns_clone=1" >&2
  echo "  Ubuntu 24.04: sysctl -w kernel.apparmor_restrict_unprivileged_userns=0" >&2
  exit 1
fi
