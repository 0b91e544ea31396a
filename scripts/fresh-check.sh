#!/usr/bin/env bash
# The README's quick start on a bare Debian 12 machine: makes a minimal root with debootstrap
# (minbase, plus the git, make, ca-certificates and sudo a new user starts with) from the Debian
# apt sources this machine is configured with, clones the commit under test into it, and runs
# the quick-start commands inside it with chroot. Nothing installed on this machine by hand can
# help the check: the root has only what debootstrap and the project's own script put there.
#
#   scripts/fresh-check.sh            make demo, then make test-release (CI's default)
#   scripts/fresh-check.sh --full     make demo, then make test (the README's two commands)
#   scripts/fresh-check.sh --demo     make demo only
#
# The bare root (before anything of the project is in it) is cached as a tarball in
# $PHASE_FRESH_CACHE (default /var/cache/phase-fresh-check), outside the clone; without the
# cache it is made from nothing. Set PHASE_FRESH_CACHE= (empty) to neither read nor write it.
# Writes the packages each step installed and its time to $PHASE_FRESH_REPORT
# (default: the work folder's report.txt, printed at the end). Needs root, debootstrap, chroot.
set -euo pipefail

mode=ci
case "${1:-}" in
  "") ;;
  --full) mode=full ;;
  --demo) mode=demo ;;
  *)
    echo "fresh-check: unknown argument '$1' (expected --full or --demo)" >&2
    exit 2
    ;;
esac

repo=$(cd "$(dirname "$0")/.." && pwd)
commit=$(git -C "$repo" rev-parse HEAD)
suite=bookworm
cache=${PHASE_FRESH_CACHE-/var/cache/phase-fresh-check}

if [ "$(id -u)" -ne 0 ]; then
  echo "fresh-check: needs root (debootstrap and chroot)" >&2
  exit 2
fi
if ! command -v debootstrap >/dev/null; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq && apt-get install -y -qq --no-install-recommends debootstrap >/dev/null
fi

# The Debian archive this machine installs from: the first configured URI that ends in /debian.
# Stanzas (deb822) or lines (one-line format) for the Debian archive and its security archive are
# copied into the root as they are; third-party repositories are left out.
debian_sources() {
  local f
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    awk 'BEGIN { RS = ""; ORS = "\n\n" } /URIs:[^\n]*\/debian(-security)?\/?([ \n]|$)/' "$f"
  done
}
debian_lines() {
  cat /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null |
    grep -E '^deb [^#]*/debian(-security)?/? ' || true
}
mirror=$( (debian_sources | sed -n 's/^URIs:[[:space:]]*//p'; debian_lines | awk '{print $2}') |
  tr ' ' '\n' | grep -E '/debian/?$' | head -n 1)
mirror=${mirror:-http://deb.debian.org/debian}

work=$(mktemp -d /var/tmp/phase-fresh-check.XXXXXX)
root="$work/root"
report=${PHASE_FRESH_REPORT:-$work/report.txt}
cleanup() {
  # Unmount whatever is still mounted below the root, deepest first, then remove it all.
  if [ -d "$root" ]; then
    for m in $(findmnt -rn -o TARGET | grep -F "$root" | sort -r || true); do
      umount -l "$m" 2>/dev/null || true
    done
  fi
  rm -rf --one-file-system "$work"
}
trap cleanup EXIT

started=$(date +%s)
mkdir -p "$root"
tarball="$cache/$suite-minbase.tar.gz"
if [ -n "$cache" ] && [ -s "$tarball" ] && tar -xzf "$tarball" -C "$root" 2>/dev/null &&
  [ -x "$root/usr/bin/git" ]; then
  echo "fresh-check: bare $suite root from the cache $tarball"
else
  rm -rf "$root" && mkdir -p "$root"
  echo "fresh-check: debootstrap --variant=minbase $suite from $mirror"
  debootstrap --variant=minbase --include=git,make,ca-certificates,sudo "$suite" "$root" \
    "$mirror" >"$work/debootstrap.log" 2>&1 || {
    tail -n 20 "$work/debootstrap.log" >&2
    echo "fresh-check: debootstrap failed" >&2
    exit 1
  }
  if [ -n "$cache" ]; then
    mkdir -p "$cache"
    tar -czf "$tarball.tmp-$$" -C "$root" . && mv "$tarball.tmp-$$" "$tarball"
  fi
fi

# The root's apt sources are this machine's Debian ones; name resolution and any apt proxy too.
rm -f "$root/etc/apt/sources.list"
if [ -n "$(debian_sources)" ]; then debian_sources >"$root/etc/apt/sources.list.d/debian.sources"; fi
if [ -n "$(debian_lines)" ]; then debian_lines >"$root/etc/apt/sources.list"; fi
[ -s "$root/etc/apt/sources.list.d/debian.sources" ] || [ -s "$root/etc/apt/sources.list" ] ||
  echo "deb $mirror $suite main" >"$root/etc/apt/sources.list"
for f in $(grep -ls 'Acquire::[a-z]*::Proxy' /etc/apt/apt.conf.d/* 2>/dev/null || true); do
  cp "$f" "$root/etc/apt/apt.conf.d/"
done
cp -L /etc/resolv.conf "$root/etc/resolv.conf" 2>/dev/null || true

mount -t proc proc "$root/proc"
mount --rbind /dev "$root/dev"
mount --make-rslave "$root/dev"
mount -t sysfs sys "$root/sys"
mount -t tmpfs tmp "$root/tmp"

# The commit under test, cloned as a user would (a plain clone has nothing beside it).
git clone -q --no-local "$repo" "$root/home/project"
git -C "$root/home/project" checkout -q "$commit"
echo "fresh-check: testing $commit in $root/home/project"

# One quick-start command in the root, with the packages it installed and its time reported.
installed() { chroot "$root" dpkg-query -W -f='${Status}\n' | grep -c 'install ok installed'; }
: >"$report"
step() {
  local before after t0 t1
  before=$(installed)
  t0=$(date +%s)
  echo "fresh-check: $*"
  chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/local/bin:/usr/bin:/bin:/usr/sbin:/sbin \
    LANG=C.UTF-8 bash -c "cd /home/project && $*"
  t1=$(date +%s)
  after=$(installed)
  printf '%-20s %4d packages installed, %4d s\n' "$*" $((after - before)) $((t1 - t0)) |
    tee -a "$report"
}

echo "bare root: $(installed) packages" | tee -a "$report"
step make demo
[ -s "$root/home/project/out/string/string.mp4" ] || {
  echo "fresh-check: make demo wrote no out/string/string.mp4" >&2
  exit 1
}
case "$mode" in
  ci) step make test-release ;;
  full) step make test ;;
esac
echo "fresh-check: passed ($mode, $(($(date +%s) - started)) s in all)"
cat "$report"
