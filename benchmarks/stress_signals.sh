#!/usr/bin/env bash
# The signal and timing tests under load (issue 25, item 7): run them N times in a row
# (default 20) while two CPU-bound processes load the machine, and print the pass and
# fail counts of each round and in all, with the tests that failed.
#
#   benchmarks/stress_signals.sh [N]
#
#   PYTHON=...          the interpreter with auvpf and pytest installed (default: python3)
#   LOAD_NICE=K         run the two load processes at nice +K relative to the script (default 0:
#                       the same priority as the tests; start the script itself with nice -n 10
#                       on a shared machine, so that both stay below everyone else)
#   SIGINT_IGNORED=1    run pytest with SIGINT ignored, as a job started with '&' by a
#                       non-interactive shell inherits it (a CI step, a battery's runner);
#                       the signal tests must pass that way too. Otherwise pytest runs with
#                       SIGINT at its default, whatever this script inherited.
#   TESTS="..."         the test ids (default: tests/test_interrupt.py and the tests of item 10)
#
# Exit status 0 when every round passed, 1 otherwise. The load is killed on exit, however
# the script ends (trap).
set -uo pipefail

rounds="${1:-20}"
python="${PYTHON:-python3}"
repo="$(cd "$(dirname "$0")/.." && pwd)"
tests="${TESTS:-tests/test_interrupt.py
tests/test_cli.py::test_an_interrupt_during_the_renames_waits_until_the_run_is_whole
tests/test_hostile.py::test_a_signal_during_the_import_is_exit_130
tests/test_hostile.py::test_a_signal_while_the_mission_is_parsed_is_exit_130}"

load=() round=""
stop_all() {  # the load, and the round's pytest with its process group (setsid below)
    [[ -n "$round" ]] && kill -TERM -- "-$round" 2>/dev/null
    for pid in "${load[@]}"; do
        kill "$pid" 2>/dev/null
    done
    for pid in "${load[@]}" $round; do
        wait "$pid" 2>/dev/null
    done
    load=() round=""
}
trap stop_all EXIT
trap 'stop_all; exit 130' INT TERM

for _ in 1 2; do
    nice -n "${LOAD_NICE:-0}" "$python" -c 'while True: pass' &
    load+=("$!")
done

cd "$repo" || exit 2
log="$(mktemp)"
passed=0 failed=0 rounds_failed=0
declare -A failures=()
echo "stress_signals: $rounds rounds, load pids ${load[*]}, SIGINT_IGNORED=${SIGINT_IGNORED:-0}, $(nproc) CPUs"
for ((i = 1; i <= rounds; i++)); do
    start=$(date +%s)
    # pytest with SIGINT ignored or at its default (a shell cannot reset a signal ignored at its
    # entry), in its own session; waited for with 'wait', which a trapped signal interrupts
    # shellcheck disable=SC2086 # one test id per word
    setsid "$python" -c 'import os, signal, sys
signal.signal(signal.SIGINT, signal.SIG_IGN if os.environ.get("SIGINT_IGNORED") == "1" else signal.SIG_DFL)
os.execv(sys.executable, [sys.executable, "-m", "pytest", *sys.argv[1:]])' -q -p no:cacheprovider -rf $tests \
        >"$log" 2>&1 &
    round=$!
    wait "$round"
    round=""
    summary="$(grep -E '^[0-9]+ (passed|failed)|^=+ .*(passed|failed)' "$log" | tail -1 | tr -d '=')"
    p=$(grep -oE '[0-9]+ passed' <<<"$summary" | awk '{s += $1} END {print s + 0}')
    f=$(grep -oE '[0-9]+ (failed|errors?)' <<<"$summary" | awk '{s += $1} END {print s + 0}')
    passed=$((passed + ${p:-0}))
    failed=$((failed + ${f:-0}))
    ((${f:-0} > 0)) && rounds_failed=$((rounds_failed + 1))
    while read -r id; do
        [[ -n "$id" ]] && failures["$id"]=$((${failures["$id"]:-0} + 1))
    done < <(grep -E '^FAILED ' "$log" | sed -E 's/^FAILED ([^ ]+).*/\1/')
    echo "round $i: ${summary:-no summary (see below)} [$(($(date +%s) - start)) s, load $(cut -d' ' -f1 /proc/loadavg)]"
    [[ -z "$summary" ]] && tail -20 "$log" && failed=$((failed + 1)) && rounds_failed=$((rounds_failed + 1))
done
rm -f "$log"
echo "stress_signals: $passed passed, $failed failed in $rounds rounds ($rounds_failed rounds with a failure)"
for id in "${!failures[@]}"; do
    echo "  failed ${failures[$id]}x: $id"
done
((failed == 0))
