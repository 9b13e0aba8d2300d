#!/bin/sh
# kfgrade: one evaluation as Moodle VPL's jail runs it, to check a jail server (as root):
#   sudo sh check_evaluation.sh
# It evaluates requested/keyframe_sample.cpp (the template: expect "Grade :=>>0") in an
# empty folder as a user that is not root (nobody), with the jail server's shipped hard
# limits, and prints what Moodle would get. Nothing of it is uploaded to Moodle.
set -eu
# A jail that runs its tasks in chroot mode (USE_NAMESPACE other than true: the jail's last
# such line, as it reads its configuration) cannot run bubblewrap in them: the kernel refuses
# user namespaces to a chrooted process, which no check here, on the host, can see.
conf=/etc/vpl/vpl-jail-system.conf
chroot_mode=""
if [ -r "$conf" ]; then
  mode=$(grep -i -E '^[[:space:]]*USE_NAMESPACE[[:space:]]*=' "$conf" | tail -n 1 \
         | sed -E 's/^[^=]*=[[:space:]]*([^#]*).*/\1/' | tr -d " \t\"'" | tr a-z A-Z)
  if [ -n "$mode" ] && [ "$mode" != TRUE ]; then
    chroot_mode=1
    echo "--- this jail server runs its tasks in chroot mode ($conf: USE_NAMESPACE=$mode):"
    echo "    bubblewrap cannot run in them, so kfgrade refuses every evaluation there. Set"
    echo "    USE_NAMESPACE=true in $conf and restart vpl-jail-system."
  fi
fi
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d /tmp/kfgrade-check-XXXXXX)
trap 'rm -rf "$work"' EXIT
for f in vpl_evaluate.sh keyframe.h model_mesh.h keyframe_framework.cpp kfgrade_reference.cpp kfgrade_seed; do
  [ -f "$here/$f" ] && cp "$here/$f" "$work/"
done
cp "$here/requested/keyframe_sample.cpp" "$work/"
cat > "$work/vpl_environment.sh" <<'END'
export VPL_SUBFILES='keyframe_sample.cpp'
export VPL_SUBFILE0='keyframe_sample.cpp'
export VPL_GRADEMIN='0.00000'
export VPL_GRADEMAX='100.00000'
export VPL_MAXTIME=60
export VPL_LANG='en_US.UTF-8'
for NEWLANG in $VPL_LANG en_US.UTF-8 C.utf8 POSIX C
do
    export LC_ALL=$NEWLANG 2> .vpl_set_locale_error
    if [ -s .vpl_set_locale_error ]; then rm .vpl_set_locale_error; continue; else break; fi
done
END
chown -R 65534:65534 "$work"
cd "$work"
as_prisoner() {
  prlimit --fsize=67108864 --nproc=500 --as=2097152000 --cpu=1800 -- \
    setpriv --reuid=65534 --regid=65534 --clear-groups --no-new-privs -- \
    env -i HOME="$work" TMPDIR=/tmp TERM=dumb PATH="${KFGRADE_BIN_DIR:-/usr/local/bin}:/usr/local/bin:/usr/bin:/bin" "$@"
}
echo "--- vpl_evaluate.sh says:"
as_prisoner bash vpl_evaluate.sh
rm -f kfgrade_reference.cpp kfgrade_seed
echo "--- vpl_execution prints (what Moodle reads):"
as_prisoner ./vpl_execution
[ -z "$chroot_mode" ] || exit 1
