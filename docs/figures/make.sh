#!/bin/sh
# Makes the pictures of the docs from the program's own output on the bundled sample and
# courses, so that they stay true after a change: docs/figures/make.sh [NAME...] makes the
# named ones (all when none are named). STEREO_AVOID is the program (default: the build
# folder's), FIGURES_DIR where the pictures go (default: this folder).
set -eu

here=$(cd "$(dirname "$0")" && pwd)
program=${STEREO_AVOID:-$here/../../build/app/stereo-avoid}
out=${FIGURES_DIR:-$here}
size=1120x700
[ -x "$program" ] || { echo "make.sh: $program: no such program; build first, or set STEREO_AVOID" >&2; exit 1; }
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export QT_QPA_PLATFORM=offscreen
export XDG_RUNTIME_DIR="$work/runtime"
mkdir -m 700 "$work/runtime"

# shot NAME FRAME [OPTION...]: the window on frame FRAME (from 0) of a source (the sample
# unless an option names another), as the program pictures it with --screenshot; FPS is the
# playback rate (default 0: as fast as the frames are processed).
shot() {
    name=$1 frame=$2
    shift 2
    "$program" --screenshot "$work/$name" --frames $((frame + 1)) --fps "${FPS:-0}" --window-size "$size" "$@" >"$work/$name.list"
    cp "$(tail -n 1 "$work/$name.list")" "$out/$name.png"
    echo "$out/$name.png"
}

# sweep OPTION...: the plot of a --sweep on the sample.
sweep() {
    "$program" --headless --frames 5 --fps 0 --report "$work/sweep.csv" "$@" >/dev/null
    cp "$work/sweep-summary.png" "$out/sweep.png"
    echo "$out/sweep.png"
}

# evaluate COURSE: the paths of a closed-loop --evaluate run, one per method.
evaluate() {
    "$program" --evaluate "$1" --report "$work/$1.csv" >/dev/null
    cp "$work/$1-$1.png" "$out/evaluate-$1.png" # the report's name, then the course's
    echo "$out/evaluate-$1.png"
}

# The sample's frames: 0 chair01, 1 garden01, 2 lantern01, 3 stones01, 4 wall01.
figure() {
    case $1 in
    window) shot window 2 ;;
    threshold-60) shot threshold-60 2 --threshold 60 ;;
    stones) shot stones 3 ;;
    rate-0.05) shot rate-0.05 3 --rate 0.05 ;;
    chair) shot chair 0 ;;
    method-mean) shot method-mean 0 --method mean ;;
    min-known-0.6) shot min-known-0.6 2 --min-known 0.6 ;;
    band) shot band 2 --band 0.3,0.8 ;;
    block-7) shot block-7 2 --block-size 7 ;;
    matcher-sgbm) shot matcher-sgbm 2 --matcher sgbm ;;
    ground-off) shot ground-off 0 --source sim:pitched --ground off ;;
    ground-fit) shot ground-fit 0 --source sim:pitched --ground fit ;;
    course) shot course 12 --source sim:corridor ;;
    teleop) shot teleop 2 --screenshot-view teleop ;;
    timeline) FPS=4 shot timeline 59 --loop ;;
    sweep) sweep --sweep threshold=40:200:20 ;;
    evaluate-dead-end) evaluate dead-end ;;
    esac
}

all="window threshold-60 stones rate-0.05 chair method-mean min-known-0.6 band block-7 matcher-sgbm ground-off
ground-fit course teleop timeline sweep evaluate-dead-end"
# shellcheck disable=SC2086 # the names are words
for name in ${*:-$all}; do
    case " $(echo $all) " in
    *" $name "*) figure "$name" ;;
    *) echo "make.sh: no figure '$name'; the figures are:" $all >&2; exit 2 ;;
    esac
done
