#!/usr/bin/env bash
# End-to-end check of one `asymov` command line: its exit status and, optionally, what it
# prints. Registered by tests/CMakeLists.txt (label "cli"); runnable by hand too.
#
#   run_cli_test.sh [OPTIONS] EXPECTED_RC REGEX -- PROGRAM [ARGS...]
#
# EXPECTED_RC  the exit status PROGRAM must return.
# REGEX        an extended regular expression (grep -E) that stdout+stderr together must
#              match; "" or "-" checks nothing.
# OPTIONS
#   --stdout RE          stdout must match RE
#   --stderr RE          stderr must match RE
#   --no-match RE        stdout+stderr must NOT match RE
#   --stdout-empty       stdout must be empty
#   --gen KIND FILE      create FILE before running (see "Generators" below)
#   --file-match FILE RE after the run, FILE must exist and match RE
#   --no-file FILE       after the run, FILE must not exist
#   --validate D P PLAN  after the run, `PROGRAM validate D P PLAN` must exit 0
#   --repeat-same        run the command twice; both runs must print the same stdout
# Any argument (of the options or of the command) may contain @TMP@: it is replaced by a
# fresh temporary directory, removed on exit.
#
# Generators (written here rather than committed, so no binary or huge file is in the tree):
#   empty                an empty file
#   nul                  a domain with a NUL byte at line 3, column 5
#   ctrl                 a domain with a control byte (0x01) at line 2, column 3
#   utf8-name            a domain with a non-ASCII byte in a name at line 3, column 16
#   crlf                 the tiny-gripper domain with CRLF line ends (valid)
#   deep-domain-N        a domain whose precondition nests N (and ...) lists, one per line:
#                        the k-th (and is on line 6+k, column 1, at depth k+2; the atom
#                        inside them is on line 7+N at depth N+3
#   deep-domain-problem  a problem for the deep-domain-N domains: (p) holds, (q) is the goal
#   deep-problem-N       a tiny-gripper problem whose goal nests N (and ...) lists, one per
#                        line: the k-th (and is on line 5+k, column 1, at depth k+2; the
#                        atom inside them is on line 6+N at depth N+3
set -u

die() {
  echo "run_cli_test.sh: $*" >&2
  exit 2
}

TMP=$(mktemp -d "${TMPDIR:-/tmp}/asymov-cli.XXXXXX") || die "cannot create a temporary dir"
trap 'rm -rf "$TMP"' EXIT
sub() { printf '%s' "${1//@TMP@/$TMP}"; }

stdout_res=() stderr_res=() nomatch_res=() gens=() filematch=() nofiles=() validate=()
stdout_empty=0 repeat=0
while [[ $# -gt 0 && $1 == --* && $1 != -- ]]; do
  case $1 in
    --stdout) stdout_res+=("$2"); shift 2 ;;
    --stderr) stderr_res+=("$2"); shift 2 ;;
    --no-match) nomatch_res+=("$2"); shift 2 ;;
    --stdout-empty) stdout_empty=1; shift ;;
    --gen) gens+=("$2" "$(sub "$3")"); shift 3 ;;
    --file-match) filematch+=("$(sub "$2")" "$3"); shift 3 ;;
    --no-file) nofiles+=("$(sub "$2")"); shift 2 ;;
    --validate) validate=("$(sub "$2")" "$(sub "$3")" "$(sub "$4")"); shift 4 ;;
    --repeat-same) repeat=1; shift ;;
    *) die "unknown option $1" ;;
  esac
done
[[ $# -ge 4 ]] || die "usage: run_cli_test.sh [OPTIONS] EXPECTED_RC REGEX -- PROGRAM [ARGS...]"
expected_rc=$1 regex=$2
[[ $3 == -- ]] || die "expected -- after EXPECTED_RC REGEX, got '$3'"
shift 3
cmd=()
for a in "$@"; do cmd+=("$(sub "$a")"); done

gripper_domain() {
  cat <<'PDDL'
(define (domain tiny-gripper)
  (:requirements :strips :typing)
  (:types room ball gripper)
  (:predicates (at-robby ?r - room) (at ?b - ball ?r - room) (free ?g - gripper)
               (carry ?b - ball ?g - gripper) (connected ?from - room ?to - room))
  (:action move :parameters (?from - room ?to - room)
    :precondition (and (at-robby ?from) (connected ?from ?to))
    :effect (and (at-robby ?to) (not (at-robby ?from))))
  (:action pick :parameters (?b - ball ?r - room ?g - gripper)
    :precondition (and (at ?b ?r) (at-robby ?r) (free ?g))
    :effect (and (carry ?b ?g) (not (at ?b ?r)) (not (free ?g))))
  (:action drop :parameters (?b - ball ?r - room ?g - gripper)
    :precondition (and (carry ?b ?g) (at-robby ?r))
    :effect (and (at ?b ?r) (free ?g) (not (carry ?b ?g)))))
PDDL
}

generate() {
  local kind=$1 file=$2 i n
  case $kind in
    empty) : >"$file" ;;
    nul) printf '(define (domain nul)\n  (:requirements :strips)\n  (:p\000redicates (p)))\n' >"$file" ;;
    ctrl) printf '(define (domain ctrl)\n  \001(:predicates (p)))\n' >"$file" ;;
    utf8-name) printf '(define (domain utf8)\n  (:requirements :strips)\n  (:predicates (caf\303\251)))\n' >"$file" ;;
    crlf) gripper_domain | sed 's/$/\r/' >"$file" ;;
    deep-domain-problem) printf '(define (problem deep-1)\n  (:domain deep)\n  (:init (p))\n  (:goal (q)))\n' >"$file" ;;
    deep-domain-*)
      n=${kind#deep-domain-}
      {
        printf '(define (domain deep)\n  (:requirements :strips)\n  (:predicates (p) (q))\n'
        printf '  (:action a\n    :parameters ()\n    :precondition\n'
        for ((i = 0; i < n; i++)); do printf '(and\n'; done
        printf '(p)'
        for ((i = 0; i < n; i++)); do printf ')'; done
        printf '\n    :effect (q)))\n'
      } >"$file"
      ;;
    deep-problem-*)
      n=${kind#deep-problem-}
      {
        printf '(define (problem deep)\n  (:domain tiny-gripper)\n'
        printf '  (:objects ra rb - room b1 - ball left - gripper)\n'
        printf '  (:init (at-robby ra) (at b1 ra) (free left) (connected ra rb) (connected rb ra))\n'
        printf '  (:goal\n'
        for ((i = 0; i < n; i++)); do printf '(and\n'; done
        printf '(at b1 rb)'
        for ((i = 0; i < n; i++)); do printf ')'; done
        printf '))\n'
      } >"$file"
      ;;
    *) die "unknown generator $kind" ;;
  esac
}

for ((g = 0; g < ${#gens[@]}; g += 2)); do generate "${gens[g]}" "${gens[g + 1]}"; done

fail=0
report() {
  echo "FAIL: $*" >&2
  fail=1
}

run_once() {
  "${cmd[@]}" >"$TMP/.stdout" 2>"$TMP/.stderr" </dev/null
}
run_once
rc=$?
echo "command: ${cmd[*]}"
echo "exit status: $rc (expected $expected_rc)"
echo "--- stdout"
cat "$TMP/.stdout"
echo "--- stderr"
cat "$TMP/.stderr"
echo "---"
cat "$TMP/.stdout" "$TMP/.stderr" >"$TMP/.all"

[[ $rc == "$expected_rc" ]] || report "exit status $rc, expected $expected_rc"
if [[ -n $regex && $regex != - ]] && ! grep -Eq -- "$regex" "$TMP/.all"; then
  report "output does not match /$regex/"
fi
for re in ${stdout_res[@]+"${stdout_res[@]}"}; do
  grep -Eq -- "$re" "$TMP/.stdout" || report "stdout does not match /$re/"
done
for re in ${stderr_res[@]+"${stderr_res[@]}"}; do
  grep -Eq -- "$re" "$TMP/.stderr" || report "stderr does not match /$re/"
done
for re in ${nomatch_res[@]+"${nomatch_res[@]}"}; do
  if grep -Eq -- "$re" "$TMP/.all"; then report "output matches /$re/, which it must not"; fi
done
if [[ $stdout_empty == 1 && -s $TMP/.stdout ]]; then report "stdout is not empty"; fi
for ((k = 0; k < ${#filematch[@]}; k += 2)); do
  f=${filematch[k]} re=${filematch[k + 1]}
  if [[ ! -f $f ]]; then
    report "file $f was not written"
  elif ! grep -Eq -- "$re" "$f"; then
    report "file $f does not match /$re/"
    cat "$f" >&2
  fi
done
for f in ${nofiles[@]+"${nofiles[@]}"}; do
  [[ ! -e $f ]] || report "file $f exists, but must not"
done
if [[ ${#validate[@]} -eq 3 ]]; then
  if ! out=$("${cmd[0]}" validate "${validate[@]}" 2>&1); then
    report "validate ${validate[*]} failed: $out"
  else
    echo "validate: $out"
  fi
fi
if [[ $repeat == 1 ]]; then
  cp "$TMP/.stdout" "$TMP/.stdout1"
  run_once
  cmp -s "$TMP/.stdout" "$TMP/.stdout1" || report "a second run printed something else: $(cat "$TMP/.stdout")"
fi
exit $fail
