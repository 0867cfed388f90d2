#!/usr/bin/env bash
# run_in_vm.sh — run one command inside a throw-away QEMU guest that has real kernel CAN.
#
#   tests/vm/run_in_vm.sh [--cache DIR] [--out DIR] [--timeout S] [--mem MB] [--smp N]
#                         [--icount SHIFT] -- CMD [ARGS...]
#
# The guest boots the host's own Debian kernel (/boot/vmlinuz-<ver>, modules from
# /lib/modules/<ver>) under TCG with a tiny busybox initramfs (built once into --cache), mounts
# the host root read-only over 9p, chroots into it, loads vcan + can-raw + sch_tbf, and brings up
#   vcan0  (mtu 72: CAN FD capable)     vcan1  (mtu 16: classic only)     lo
# then runs CMD in the same working directory as on the host (read-only; /tmp is a writable
# tmpfs in which the host's /tmp directories are bound read-only).
# Inside: ZEUS_VM=1, ZEUS_VM_OUT=/tmp/zeus-vm-out (a writable share; ends up in --out DIR).
# CMD's stdout+stderr are printed on the host after the guest stops; the exit status is CMD's.
# --icount SHIFT: the guest's clocks advance 2^SHIFT ns per emulated instruction and skip idle
# time (-icount shift=SHIFT,sleep=off): guest timing measures the guest, not the host's load.
# Special statuses: 77 = skipped (no qemu, kernel or modules; message says why),
#                   124 = timeout (guest killed), 125 = guest died before CMD reported.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cache="${ZEUS_VM_CACHE:-${TMPDIR:-/tmp}/zeus-vm-cache}"
out=""
timeout_s="${ZEUS_VM_TIMEOUT:-90}"
mem_mb=1024
smp=2
icount=""

die() { echo "run_in_vm: $*" >&2; exit 125; }
skip() { echo "run_in_vm: SKIP: $*" >&2; exit 77; }

while (($#)); do
  case "$1" in
    --cache) cache="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --timeout) timeout_s="$2"; shift 2 ;;
    --mem) mem_mb="$2"; shift 2 ;;
    --smp) smp="$2"; shift 2 ;;
    --icount) icount="$2"; shift 2 ;;
    --) shift; break ;;
    -h | --help) sed -n '2,19p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) break ;;
  esac
done
(($#)) || die "no command given (usage: run_in_vm.sh [options] -- CMD [ARGS...])"
[[ "$timeout_s" =~ ^[0-9]+$ ]] || die "--timeout must be whole seconds, got '$timeout_s'"
[[ -z "$icount" || "$icount" =~ ^[0-9]+$ ]] || die "--icount must be a shift 0..10, got '$icount'"
accel=(-machine pc)
[[ -n "$icount" ]] && accel+=(-icount "shift=$icount,sleep=off")

qemu="$(command -v qemu-system-x86_64 || true)"
[[ -n "$qemu" ]] || skip "qemu-system-x86_64 not installed (apt-get install qemu-system-x86)"
command -v cpio >/dev/null || skip "cpio not installed"
busybox="$(command -v busybox || true)"
[[ -n "$busybox" ]] && file -L "$busybox" 2>/dev/null | grep -q 'statically linked' ||
  skip "a static busybox is needed (apt-get install busybox-static)"

# The newest installed kernel that has its modules next to it.
kver=""
for image in $(ls -1v /boot/vmlinuz-* 2>/dev/null | sort -rV); do
  v="${image#/boot/vmlinuz-}"
  if [[ -d "/lib/modules/$v/kernel" ]]; then kver="$v"; break; fi
done
[[ -n "$kver" ]] || skip "no /boot/vmlinuz-<ver> with /lib/modules/<ver> (apt-get install linux-image-amd64)"
kernel="/boot/vmlinuz-$kver"
[[ -r "$kernel" ]] || skip "$kernel is not readable by $(id -un)"
moddir="/lib/modules/$kver/kernel"
boot_modules=(drivers/virtio/virtio_ring drivers/virtio/virtio drivers/virtio/virtio_pci_modern_dev
  drivers/virtio/virtio_pci_legacy_dev drivers/virtio/virtio_pci fs/netfs/netfs fs/fscache/fscache
  net/9p/9pnet net/9p/9pnet_virtio fs/9p/9p)
for m in "${boot_modules[@]}"; do
  [[ -f "$moddir/$m.ko" || -f "$moddir/$m.ko.xz" ]] || skip "module $moddir/$m.ko missing"
done
[[ -f "$moddir/drivers/net/can/vcan.ko" || -f "$moddir/drivers/net/can/vcan.ko.xz" ]] ||
  skip "vcan module missing for $kver"

# ---- initramfs (cached; rebuilt when this script or the kernel changes) ----
mkdir -p "$cache"
stamp="$( (cat "${BASH_SOURCE[0]}"; echo "$kver") | sha1sum | cut -c1-12)"
initrd="$cache/initramfs-$kver-$stamp.cpio.gz"
if [[ ! -s "$initrd" ]]; then
  staging="$(mktemp -d "$cache/staging.XXXXXX")"
  trap 'rm -rf "$staging"' EXIT
  mkdir -p "$staging"/{bin,dev,proc,sys,host,modules}
  cp "$busybox" "$staging/bin/busybox"
  for m in "${boot_modules[@]}"; do
    name="$(basename "$m")"
    if [[ -f "$moddir/$m.ko" ]]; then cp "$moddir/$m.ko" "$staging/modules/$name.ko"
    else xz -dc "$moddir/$m.ko.xz" >"$staging/modules/$name.ko"; fi
  done
  printf '%s\n' "${boot_modules[@]##*/}" >"$staging/modules/order"
  cat >"$staging/init" <<'EOF'
#!/bin/busybox sh
# PID 1 of the guest: mount the host root, chroot, run the job, report, power off.
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc
mount -t devtmpfs dev /dev
fail() { echo "ZEUS_VM_INIT_FAIL $*"; reboot -f; }
while read -r m; do insmod "/modules/$m.ko" 2>/dev/null || fail "insmod $m"; done </modules/order
mount -t 9p -o trans=virtio,version=9p2000.L,msize=512000,cache=loose,ro host /host || fail "mount host root"
mount -t proc proc /host/proc && mount -t sysfs sys /host/sys && mount -t devtmpfs dev /host/dev ||
  fail "mount proc/sys/dev"
# A writable /tmp for the job, but the host's own /tmp entries stay visible (read-only) under
# it: a checkout or build tree that lives in /tmp must still be reachable from the guest.
mkdir -p /hosttmp && mount -o bind /host/tmp /hosttmp || fail "bind host /tmp"
mount -t tmpfs -o mode=1777 tmp /host/tmp && mount -t tmpfs run /host/run || fail "mount tmpfs"
for d in /hosttmp/*; do
  [ -d "$d" ] || continue
  mkdir -p "/host/tmp/${d##*/}" && mount -o bind "$d" "/host/tmp/${d##*/}"
done
mkdir -p /host/dev/shm /host/dev/pts /host/tmp/zeus-vm-out
mount -t tmpfs -o mode=1777 shm /host/dev/shm
mount -t devpts devpts /host/dev/pts
mount -t 9p -o trans=virtio,version=9p2000.L,msize=512000 out /host/tmp/zeus-vm-out || fail "mount out share"
echo "ZEUS_VM_BOOTED"
chroot /host /bin/sh /tmp/zeus-vm-out/guest.sh
echo "ZEUS_VM_DONE"
sync
reboot -f
EOF
  chmod +x "$staging/init"
  (cd "$staging" && find . | cpio -o -H newc --quiet | gzip -1) >"$staging.cpio.gz"
  mv -f "$staging.cpio.gz" "$initrd"
  rm -rf "$staging"
  trap - EXIT
fi

# ---- the job ----
if [[ -n "$out" ]]; then
  mkdir -p "$out"
  share="$(cd "$out" && pwd)"
  rm -f "$share/rc" "$share/output.log" "$share/guest.sh" "$share/console.log"
  cleanup_share=false
else
  share="$(mktemp -d "${TMPDIR:-/tmp}/zeus-vm-out.XXXXXX")"
  cleanup_share=true
fi
chmod 0777 "$share"
{
  echo "# generated by run_in_vm.sh: guest-side setup, then the job"
  echo 'export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/tmp'
  echo 'export ZEUS_VM=1 ZEUS_VM_OUT=/tmp/zeus-vm-out LANG=C.UTF-8'
  echo 'o=/tmp/zeus-vm-out'
  echo 'setup() {'
  echo '  modprobe vcan && modprobe can-raw && modprobe sch_tbf || return 1'
  echo '  ip link set lo up || return 1'
  echo '  ip link add dev vcan0 type vcan && ip link set vcan0 mtu 72 && ip link set vcan0 up || return 1'
  echo '  ip link add dev vcan1 type vcan && ip link set vcan1 mtu 16 && ip link set vcan1 up || return 1'
  echo '}'
  echo 'if ! setup >"$o/output.log" 2>&1; then echo "ZEUS_VM_SETUP_FAIL"; cat "$o/output.log"; echo 125 >"$o/rc"; exit 0; fi'
  printf 'cd %q 2>/dev/null || cd /tmp\n' "$PWD"
  printf '%q ' "$@"
  echo '>>"$o/output.log" 2>&1 </dev/null'
  echo 'echo $? >"$o/rc.tmp" && mv "$o/rc.tmp" "$o/rc"'
} >"$share/guest.sh"

console="$share/console.log"
set +e
timeout --kill-after=5 "$timeout_s" "$qemu" "${accel[@]}" -cpu max -m "$mem_mb" -smp "$smp" \
  -nographic -no-reboot -nic none -monitor none -serial "file:$console" \
  -kernel "$kernel" -initrd "$initrd" -append "console=ttyS0 quiet panic=-1 loglevel=3" \
  -virtfs local,path=/,mount_tag=host,security_model=none,readonly=on,multidevs=remap \
  -virtfs "local,path=$share,mount_tag=out,security_model=none" </dev/null >/dev/null 2>"$share/qemu.err"
qemu_rc=$?
set -e

[[ -f "$share/output.log" ]] && cat "$share/output.log"
rc=125
if [[ -f "$share/rc" ]]; then
  rc="$(cat "$share/rc")"
elif ((qemu_rc == 124 || qemu_rc == 137)); then
  echo "run_in_vm: TIMEOUT after ${timeout_s}s; console tail:" >&2
  tail -n 30 "$console" >&2 || true
  rc=124
else
  echo "run_in_vm: guest stopped without a result (qemu status $qemu_rc); console tail:" >&2
  tail -n 30 "$console" >&2 || true
  cat "$share/qemu.err" >&2 || true
fi
if $cleanup_share; then rm -rf "$share"; fi
exit "$rc"
