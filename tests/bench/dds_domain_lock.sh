# dds_domain_lock.sh — sourced by the harnesses that start DDS processes by hand (ddsperf,
# zeusd, commanders): lock_dds_domain NAME [COUNT] picks COUNT consecutive DDS domains (1 by
# default) that no parallel test or harness uses and sets $domain to the first. It is the
# allocator of tests/common (zeus/testing/dds_domain.hpp): an exclusive flock on
# /tmp/zeus-test-dds-domain-N.lock for each N, in 10..229, held on file descriptors of this
# shell, so the kernel releases them when the harness and every child that inherited them have
# ended, even on SIGKILL. (Choosing by pid alone, 100 + $$ % 100, let two runs whose pids differ
# by a multiple of 100 share a domain.) bench_dds_link runs its secured cases on the 3 domains
# after ZEUS_DDS_DOMAIN's: a harness running it locks 4.
lock_dds_domain() {
  local who="$1" count="${2:-1}" d k i fd
  local -a held
  domain=""
  for ((k = 0; k + count <= 220; k++)); do
    d=$((10 + ($$ + k) % (221 - count)))
    held=()
    for ((i = 0; i < count; i++)); do
      exec {fd}>"/tmp/zeus-test-dds-domain-$((d + i)).lock" || break
      if ! flock -n "$fd"; then
        exec {fd}>&-
        break
      fi
      held+=("$fd")
    done
    if ((${#held[@]} == count)); then
      domain=$d
      return 0
    fi
    for fd in "${held[@]}"; do exec {fd}>&-; done
  done
  echo "$who: no $count free DDS domain(s) in 10..229 (each held by a running test or harness)" >&2
  exit 1
}
