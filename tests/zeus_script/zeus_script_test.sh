#!/usr/bin/env bash
# zeus_script_test.sh SOURCE_DIR — checks ./zeus and the bench scripts it calls refuse what they
# do not take, naming it, before any work. The scripts run from a scratch copy of the checkout
# whose package list names a package that does not exist, with ZEUS_NO_INSTALL=1: a command
# that got past its argument check stops at the missing package instead of installing or
# building, and says so, which the expectations below tell apart.
set -uo pipefail
src="${1:?usage: zeus_script_test.sh SOURCE_DIR}"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
mkdir -p "$scratch/.ci" "$scratch/tests/bench" "$scratch/build/bench"
cp "$src/zeus" "$scratch/zeus"
cp "$src/tests/bench/run_benchmarks.sh" "$scratch/tests/bench/"
missing_package="zeus-no-such-package"
echo "$missing_package" >"$scratch/.ci/debian-packages.txt"
export ZEUS_NO_INSTALL=1 ZEUS_BUILD_DIR="$scratch/build"
unset CI

failures=0 checks=0
# expect STATUS TEXT CMD...: CMD exits with STATUS (nonzero: any nonzero) and prints TEXT.
expect() {
  local want="$1" text="$2"
  shift 2
  checks=$((checks + 1))
  local output rc
  output="$(cd "$scratch" && "$@" 2>&1)"
  rc=$?
  local ok=1
  if [[ "$want" == nonzero ]]; then ((rc != 0)) || ok=0; else ((rc == want)) || ok=0; fi
  [[ "$output" == *"$text"* ]] || ok=0
  if ((ok)); then
    echo "ok: $* -> $rc"
  else
    failures=$((failures + 1))
    echo "FAILED: $* exited $rc (wanted $want) and printed:"
    sed 's/^/  | /' <<<"$output"
    echo "  (wanted it to contain: $text)"
  fi
}
past_arguments="(ZEUS_NO_INSTALL=1, so not installing them): $missing_package"

# Commands that take no arguments.
expect nonzero "./zeus build takes no arguments (got: '--bogus')" ./zeus build --bogus
expect nonzero "./zeus deps takes no arguments (got: 'x')" ./zeus deps x
expect nonzero "./zeus lint takes no arguments (got: '--fix')" ./zeus lint --fix
expect nonzero "unknown command: frob" ./zeus frob
expect 0 "./zeus test [ctest args]" ./zeus help
# ./zeus test: ctest's selection arguments pass, anything else is refused.
expect nonzero "./zeus test: unknown argument '--bogus'" ./zeus test --bogus
expect nonzero "./zeus test: unknown argument 'foo'" ./zeus test foo
expect nonzero "./zeus test: unknown argument 'extra'" ./zeus test -R foo extra
expect nonzero "./zeus test: '-R' needs a value" ./zeus test -R
expect nonzero "$past_arguments" ./zeus test -R foo -L unit -E x --rerun-failed
expect 0 "-R --tests-regex" ./zeus test --help
expect nonzero "with CI=true runs the whole suite and takes no arguments (got: -L unit)" \
  env CI=true ./zeus test -L unit
# ./zeus perf and ./zeus bench: checked by the scripts they run, before anything else.
expect nonzero "run_benchmarks.sh: unknown flag '--bogus'" ./zeus perf --bogus
expect nonzero "run_benchmarks.sh: one FILTER at most, got 2 arguments (dbc can)" ./zeus perf dbc can
expect nonzero "$past_arguments" ./zeus perf dbc
expect nonzero "./zeus bench: unknown argument '--bogus'" ./zeus bench --bogus
expect nonzero "./zeus bench: unknown argument '--seconds'" ./zeus bench --headless --seconds 5
expect nonzero "./zeus bench: '--duration' needs a value" ./zeus bench --duration
expect nonzero "./zeus bench: --duration: 'soon' is not a number of seconds" ./zeus bench --duration soon
expect nonzero "./zeus bench: --scenario: 'nowhere.yaml' is not a file" ./zeus bench --scenario nowhere.yaml
expect nonzero "./zeus bench: --client: 'sin' is not known" ./zeus bench --client=sin
expect nonzero "./zeus bench: '--headless' takes no value" ./zeus bench --headless=1
expect nonzero "./zeus bench: ZEUS_BENCH_CLIENT=sin is not known" env ZEUS_BENCH_CLIENT=sin ./zeus bench
expect 0 "" ./zeus bench --check-args --headless --duration 60 --can vcan0
expect nonzero "$past_arguments" ./zeus bench --headless --duration 60
# zeus-bench's own flag table and the script's lists agree (when zeus-bench is built).
if [[ -x "${ZEUS_BENCH_BINARY:-}" ]]; then
  checks=$((checks + 1))
  script_flags="$(sed -n 's/^BENCH_\(VALUE\|FLAG\)_ARGS=(\(.*\))$/\2/p' "$src/zeus" | tr ' ' '\n' | sort)"
  binary_flags="$("$ZEUS_BENCH_BINARY" --list-flags | cut -d' ' -f1 | sort)"
  if [[ "$script_flags" == "$binary_flags" && -n "$script_flags" ]]; then
    echo "ok: the zeus script and zeus-bench --list-flags name the same flags"
  else
    failures=$((failures + 1))
    echo "FAILED: the zeus script's bench flags differ from zeus-bench --list-flags:"
    diff <(echo "$script_flags") <(echo "$binary_flags") | sed 's/^/  | /'
  fi
fi
# The scripts called directly.
expect nonzero "run_benchmarks.sh: unknown flag '-x'" tests/bench/run_benchmarks.sh build out -x
expect nonzero "run_benchmarks.sh: usage" tests/bench/run_benchmarks.sh build
expect nonzero "no benchmark or harness name contains 'nothing_has_this'" \
  tests/bench/run_benchmarks.sh build out nothing_has_this
# Installing: ZEUS_NO_INSTALL=1 lists what is missing; another value is refused.
expect nonzero "$past_arguments" ./zeus deps
expect nonzero "ZEUS_NO_INSTALL must be 0 or 1, not 'yes'" env ZEUS_NO_INSTALL=yes ./zeus build

# Nothing above may have started work: no bench session, no benchmark output, no configure.
for made in build/bench-session out build/build.ninja build/CMakeCache.txt; do
  checks=$((checks + 1))
  if [[ -e "$scratch/$made" ]]; then
    failures=$((failures + 1))
    echo "FAILED: $made exists, so a refused command did work"
  fi
done
echo "$((checks - failures)) passed, $failures failed"
((failures == 0))
