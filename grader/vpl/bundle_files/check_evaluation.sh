#!/bin/sh
# kfgrade: one evaluation as Moodle VPL's jail runs it, to check a jail server (as root):
#   sudo sh check_evaluation.sh
# It evaluates requested/keyframe_sample.cpp (the template: expect "Grade :=>>0") in an
# empty folder as a user that is not root (nobody), with the jail server's shipped hard
# limits, and prints what Moodle would get. Nothing of it is uploaded to Moodle.
set -eu
# A jail that runs its tasks in chroot mode (USE_NAMESPACE anything but true) cannot run
# bubblewrap in them: the kernel refuses user namespaces to a chrooted process, which no
# check here, on the host, can see. Its configuration read as the jail reads it
# (configurationFile.cpp and Util::trimAndRemoveQuotes at 1731d967): comment lines skipped,
# KEY = VALUE up to a '#', spaces (not tabs) trimmed, one pair of quotes removed, the last
# line wins, TRUE in any case; no line: true.
conf=${VPL_JAIL_CONF:-/etc/vpl/vpl-jail-system.conf}  # (another path: a test's own)
chroot_mode=""
if [ -r "$conf" ]; then
  mode=$(awk '
    /^[ \t]*(#.*)?$/ { next }
    match($0, /^[ \t]*[^ \t]+[ \t]*=[ \t]*/) {
      key = substr($0, 1, RLENGTH); value = substr($0, RLENGTH + 1)
      sub(/^[ \t]*/, "", key); sub(/[ \t]*=[ \t]*$/, "", key)
      if (toupper(key) != "USE_NAMESPACE") next
      sub(/#.*/, "", value)
      while (substr(value, 1, 1) == " ") value = substr(value, 2)
      while (length(value) > 0 && substr(value, length(value), 1) == " ") value = substr(value, 1, length(value) - 1)
      first = substr(value, 1, 1); last = substr(value, length(value), 1)
      if (length(value) > 1 && first == last && (first == "\047" || first == "\"")) value = substr(value, 2, length(value) - 2)
      found = 1; mode = value
    }
    END { if (found && toupper(mode) != "TRUE") printf "[%s]", mode }' "$conf")
  if [ -n "$mode" ]; then
    chroot_mode=1
    echo "--- this jail server runs its tasks in chroot mode ($conf: USE_NAMESPACE=$mode, not true):"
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
  prlimit --fsize=67108864 --nproc=500 --nofile=20000 --cpu=1800 -- \
    setpriv --reuid=65534 --regid=65534 --clear-groups --no-new-privs -- \
    env -i HOME="$work" TMPDIR=/tmp TERM=dumb PATH="${KFGRADE_BIN_DIR:-/usr/local/bin}:/usr/local/bin:/usr/bin:/bin" "$@"
}
echo "--- vpl_evaluate.sh says:"
as_prisoner bash vpl_evaluate.sh
rm -f kfgrade_reference.cpp kfgrade_seed
echo "--- vpl_execution prints (what Moodle reads):"
as_prisoner ./vpl_execution
[ -z "$chroot_mode" ] || exit 1
