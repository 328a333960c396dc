#!/usr/bin/env bash
# Tries the README's two commands as a new user would: a minbase Debian 12 root made with
# debootstrap, the committed project (HEAD) cloned into it, then, as root inside it,
#   bash scripts/run_main.sh   and   bash scripts/test.sh
# Prints each command's last lines, its exit code and its wall time; exits 0 only when both
# exit 0. Needs root, debootstrap (installed here if missing) and a Debian mirror.
#
#   scripts/check_fresh_debian.sh [ROOT_DIR]     (default /var/tmp/bipedsim-fresh, made anew)
#
# The mirror is the first Debian one named in this machine's apt sources. Full logs stay in
# ROOT_DIR/root/{run_main,test}.log. Too long for CI (a download, three builds and the suite):
# run it whenever install_deps.sh, the CMake dependencies or the README's commands change.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
root=${1:-/var/tmp/bipedsim-fresh}
suite=bookworm

if [ "$(id -u)" -ne 0 ]; then echo "check_fresh_debian.sh: run as root" >&2; exit 2; fi

# The first URI of a Debian archive in the machine's apt sources (deb822 or one-line format).
debian_mirror() {
  local files=(/etc/apt/sources.list /etc/apt/sources.list.d/*.sources /etc/apt/sources.list.d/*.list)
  local f
  for f in "${files[@]}"; do
    [ -f "$f" ] || continue
    grep -hoE '(URIs:[[:space:]]*|^deb[[:space:]]+(\[[^]]*\][[:space:]]+)?)[a-z]+://[^[:space:]]+' "$f" \
      | grep -oE '[a-z]+://[^[:space:]]+' | grep -E '/debian/?$' | head -n1
  done | head -n1
}

mirror=$(debian_mirror)
if [ -z "$mirror" ]; then echo "check_fresh_debian.sh: no Debian mirror in /etc/apt" >&2; exit 2; fi
command -v debootstrap >/dev/null || { apt-get update && apt-get install -y debootstrap; }

if mountpoint -q "$root/proc" 2>/dev/null; then
  echo "check_fresh_debian.sh: $root is in use (mounted)" >&2; exit 2
fi
rm -rf "$root"
echo "== debootstrap --variant=minbase $suite from $mirror into $root"
start=$(date +%s)
debootstrap --variant=minbase "$suite" "$root" "$mirror" >"$root.debootstrap.log" 2>&1 \
  || { tail -n 20 "$root.debootstrap.log"; exit 1; }
# A Debian 12 install's sources: the release, its updates and its security archive.
security=${mirror%/debian*}/debian-security
cat >"$root/etc/apt/sources.list" <<EOF
deb $mirror $suite main
deb $mirror $suite-updates main
deb $security $suite-security main
EOF
cp /etc/resolv.conf "$root/etc/resolv.conf"
# The certificate authorities this machine adds to Debian's (a proxy that re-signs HTTPS): a
# machine on this network has them, and npm's downloads need them. ca-certificates, which
# install_deps.sh installs, puts them in the root's bundle.
mkdir -p "$root/usr/local/share/ca-certificates"
cp /usr/local/share/ca-certificates/*.crt "$root/usr/local/share/ca-certificates/" 2>/dev/null || true
echo "   $(( $(date +%s) - start )) s"

echo "== cloning $(git -C "$repo" rev-parse --short HEAD) (the committed tree) into /root/bipedsim"
git clone --quiet --no-local --no-hardlinks "$repo" "$root/root/bipedsim"

# Runs one command as root inside the root, in a mount namespace of its own (so /proc, /sys and
# /dev are unmounted whatever happens), with a bare environment. Prints its tail, code and time.
run_in_root() {
  local name=$1 cmd=$2 code=0 t0 t1
  t0=$(date +%s)
  unshare --mount --propagation private bash -c '
    set -e
    r=$1
    mount -t proc proc "$r/proc"
    mount --rbind /sys "$r/sys"
    mount --rbind /dev "$r/dev"
    mount -t tmpfs -o mode=1777 tmpfs "$r/dev/shm"
    exec chroot "$r" /usr/bin/env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
      TERM=dumb ${CI:+CI=$CI} /bin/bash -c "cd /root/bipedsim && $2"
  ' _ "$root" "$cmd" >"$root/root/$name.log" 2>&1 || code=$?
  t1=$(date +%s)
  echo "== $cmd  (exit $code, $(( t1 - t0 )) s; log $root/root/$name.log)"
  tail -n 8 "$root/root/$name.log" | sed 's/^/   | /'
  return "$code"
}

status=0
run_in_root run_main "bash scripts/run_main.sh" || status=1
run_in_root test "bash scripts/test.sh" || status=1
echo "== $( [ $status -eq 0 ] && echo "both commands exit 0" || echo "FAILED") in a bare Debian 12 ($(( $(date +%s) - start )) s in all)"
exit $status
