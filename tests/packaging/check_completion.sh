#!/bin/bash
# Sources the bash completion of stereo-avoid and completes command lines with it, as bash does on
# TAB: COMP_WORDS split at : and = as bash splits them, COMP_CWORD the word under the cursor.
#   check_completion.sh COMPLETION_FILE PROGRAM
set -u
completion=$1
program=$2
failures=0

fail()
{
    echo "FAIL: $*" >&2
    failures=$((failures + 1))
}

[[ -f $completion ]] || { echo "FAIL: no completion file $completion" >&2; exit 1; }
# shellcheck source=/dev/null
source "$completion" || { echo "FAIL: sourcing $completion failed" >&2; exit 1; }
[[ $(complete -p stereo-avoid 2>&1) == "complete -F _stereo_avoid stereo-avoid" ]] \
    || fail "stereo-avoid is not completed by _stereo_avoid: $(complete -p stereo-avoid 2>&1)"

# The replies to the words given, the last being the one completed, one per line, sorted.
replies()
{
    COMP_WORDS=("$@")
    COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
    COMP_LINE="$*"
    COMP_POINT=${#COMP_LINE}
    COMPREPLY=()
    _stereo_avoid stereo-avoid "${COMP_WORDS[COMP_CWORD]}" "${COMP_WORDS[COMP_CWORD - 1]}"
    printf '%s\n' "${COMPREPLY[@]}" | sort
}

# expect "WORDS..." -- WANTED...: the replies are exactly the wanted ones.
expect()
{
    local words=() wanted
    while [[ $1 != -- ]]; do words+=("$1"); shift; done
    shift
    wanted=$(printf '%s\n' "$@" | sort)
    local got
    got=$(replies "${words[@]}")
    [[ $got == "$wanted" ]] || fail "'${words[*]}' completes to [${got//$'\n'/ }], not [${wanted//$'\n'/ }]"
}

# includes WORDS... -- WANTED...: the replies include the wanted ones.
includes()
{
    local words=() got item
    while [[ $1 != -- ]]; do words+=("$1"); shift; done
    shift
    got=$(replies "${words[@]}")
    for item in "$@"; do
        grep -qxF -- "$item" <<<"$got" || fail "'${words[*]}' does not offer '$item' (it offers: ${got//$'\n'/ })"
    done
}

expect stereo-avoid --mat -- --matcher
expect stereo-avoid --matcher '' -- sad bm sgbm
expect stereo-avoid --matcher sg -- sgbm
expect stereo-avoid --matcher = s -- sad sgbm
expect stereo-avoid --frames '' --
includes stereo-avoid --source '' -- sample dc1394 dc1394: v4l2: video: dir: replay:
includes stereo-avoid --evaluate '' -- corridor dead-end
includes stereo-avoid --sweep '' -- threshold= method=
expect stereo-avoid --sweep method = mean, -- mean,mean mean,threshold mean,multi

# Files and folders where an option takes them; after replay: only the part after the colon is
# replaced, as readline does.
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
mkdir "$scratch/session1"
touch "$scratch/report.csv" "$scratch/course.json" "$scratch/notes.txt"
cd "$scratch" || exit 1
expect stereo-avoid --source replay : se -- session1
expect stereo-avoid --source dir : -- session1
expect stereo-avoid --record '' -- session1
expect stereo-avoid --report rep -- report.csv
expect stereo-avoid --evaluate cou -- course.json
cd - >/dev/null || exit 1

# What --help lists: every option is offered after --, and an option that allows a fixed set of
# names (its "Allowed: a, b or c;") completes to exactly those names.
help=$(QT_QPA_PLATFORM=offscreen "$program" --help) || fail "$program --help failed"
help=$(sed -e '1,/^Options:$/d' <<<"$help" | awk '/^  -/ { if (line) print line; line = $0; next }
                                              { sub(/^ +/, " "); line = line $0 } END { print line }')
options=$(replies stereo-avoid --)
option_count=0
while IFS= read -r line; do
    [[ $line =~ ^\ \ (-[a-zA-Z],\ )?(--[a-z0-9-]+) ]] || continue
    option=${BASH_REMATCH[2]}
    option_count=$((option_count + 1))
    grep -qxF -- "$option" <<<"$options" || fail "--help lists $option, the completion does not offer it"
    if [[ $line =~ Allowed:\ ([^\;]+)\; ]]; then
        allowed=${BASH_REMATCH[1]}
        allowed=${allowed//, /$'\n'}
        allowed=${allowed// or /$'\n'}
        [[ $allowed == *' '* ]] && continue # a range ("a number from 0 to 1"), not names
        mapfile -t names <<<"$allowed"
        expect stereo-avoid "$option" '' -- "${names[@]}"
    fi
done <<<"$help"
((option_count > 20)) || fail "only $option_count options found in $program --help"

if ((failures > 0)); then
    echo "$failures completion check(s) failed" >&2
    exit 1
fi
echo "bash completion: $option_count options of --help checked"
