#!/usr/bin/env bash
# The real VPL jail (vpl-jail-system 1731d967, jcrodriguez-dis/vpl-jail-system, GPL-3, as
# shipped beside the project in ../shared/vendor/ and copied, unchanged, into ci/vendor/),
# built with its autotools and installed as its install-vpl-sh would: the server and its
# launchers in /usr/sbin/vpl, its init script, and its shipped configuration kept for the
# tests (tests/real_vpl_jail.py starts it from there). Root only; safe to run again: it
# rebuilds only when the installed one is not this source.
set -euo pipefail
cd "$(dirname "$0")/.."
# (The service's image needs no jail: docker/Dockerfile sets KFGRADE_SKIP_VPL_JAIL=1.)
[ -z "${KFGRADE_SKIP_VPL_JAIL:-}" ] || exit 0
[ "$(id -u)" -eq 0 ] || { echo "build-vpl-jail.sh: the jail installs as root; skipped" >&2; exit 0; }
tarball=ci/vendor/vpl-jail-system-1731d967.tar.gz
expected=c5d5cfe37fecf4492663a3eda01705fc6b487e37d20ca0b7153c03a910be20ab
echo "$expected  $tarball" | sha256sum --check --quiet
programs=/usr/sbin/vpl
stamp=$programs/.kfgrade-built-from
if [ -x "$programs/vpl-jail-server" ] && [ "$(cat "$stamp" 2>/dev/null)" = "$expected" ]; then
  exit 0
fi
work=$(mktemp -d /var/tmp/kfgrade-jail-build-XXXXXX)
trap 'rm -rf "$work"' EXIT
tar -xzf "$tarball" -C "$work"
src=$work/vpl-jail-system
(cd "$src" && autoreconf -i > "$work/build.log" 2>&1 && ./configure >> "$work/build.log" 2>&1 \
   && make -j2 >> "$work/build.log" 2>&1) || { tail -n 40 "$work/build.log" >&2; exit 1; }
mkdir -p "$programs" /etc/vpl
install -m 0755 "$src/src/vpl-jail-server" "$programs/vpl-jail-server"
for launcher in "$src"/launchers/*.sh; do install -m 0755 "$launcher" "$programs/"; done
install -m 0755 "$src/vpl-jail-system.initd" "$programs/vpl-jail-system"
install -m 0644 "$src/vpl-jail-system.conf" "$programs/vpl-jail-system.conf.shipped"
echo "$expected" > "$stamp"
echo "the real VPL jail is built: $programs/vpl-jail-server"
