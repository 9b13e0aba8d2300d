#!/bin/sh
# kfgrade: one evaluation as Moodle VPL's jail runs it, to check a jail server (as root):
#   sudo sh check_evaluation.sh
# It evaluates requested/keyframe_sample.cpp (the template: expect "Grade :=>>0") in an
# empty folder as a user that is not root (nobody), with the jail server's shipped hard
# limits, and prints what Moodle would get. Nothing of it is uploaded to Moodle.
set -eu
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
