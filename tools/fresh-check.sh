#!/usr/bin/env bash
# The README promises that its two commands work on a fresh Debian 12
# machine. This machine (and CI, which is this machine) has every package
# installed already, so a missing install step never shows here. This script
# checks the promise where it can show: in a bare Debian 12 root (minbase +
# build-essential, cmake, git, ca-certificates, no CUDA) it clones a
# committed ref of this repository and runs tools/setup.sh, checks that
# out/cornell-box.png is a PNG, then runs tools/test.sh.
#
#   sudo tools/fresh-check.sh [REF]        REF (or $PENUMBRA_FRESH_REF) defaults to HEAD
#
# Only committed history is checked: a newcomer clones, so uncommitted
# changes must not make the check pass.
#
# Environment:
#   PENUMBRA_FRESH_KEEP=1      keep the work folder (root and clone) for a look afterwards
#   PENUMBRA_FRESH_TMPFS=0     work on disk even when there is memory for a tmpfs (12 GiB free)
#   PENUMBRA_FRESH_REBUILD=1   bootstrap the base root again although a cached one exists
#   PENUMBRA_FRESH_CACHE=DIR   base-root tarballs and downloaded .debs (default /var/cache/penumbra)
#   PENUMBRA_FRESH_LOGS=DIR    one folder of step logs per run (default /var/log/penumbra/fresh-check)
#   PENUMBRA_FRESH_TMP=DIR     where the work folder is made (default /var/tmp)
#   PENUMBRA_FRESH_MIRROR, PENUMBRA_FRESH_SECURITY_MIRROR   Debian mirrors (default deb.debian.org)
#
# Exit status: 0 passed; 1 a README step failed (the project's fault);
# 2 usage error or refused; 3 the check itself could not run (bootstrap,
# network, mounts), which says nothing about the project.
set -euo pipefail

script=$(readlink -f "${BASH_SOURCE[0]}")
repo=$(cd "$(dirname "$script")/.." && pwd)

die() {  # status, message
  echo "fresh-check: $2" >&2
  exit "$1"
}

if [[ "${1:-}" == -h || "${1:-}" == --help ]]; then
  sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$script"
  exit 0
fi
(($# <= 1)) || die 2 "usage: sudo tools/fresh-check.sh [REF]"
if [[ $(id -u) -ne 0 ]]; then
  die 2 "must run as root (it runs debootstrap, chroot and mount): sudo tools/fresh-check.sh ${1:-}"
fi

# Private mount and PID namespaces: the root's mounts never show on the
# host, and if this run is killed outright (SIGKILL, which runs no trap; a CI
# job's timeout) the kernel kills every process it started, the chroot's
# included, and drops the mounts with them. The EXIT trap below still stops
# the steps and unmounts in order on every other way out.
if [[ "${_PENUMBRA_FRESH_NS:-}" != 1 ]]; then
  command -v unshare >/dev/null || die 3 "unshare (util-linux) is missing"
  exec unshare --mount --propagation private --pid --fork --kill-child --mount-proc \
    env _PENUMBRA_FRESH_NS=1 "$BASH" "$script" "$@"
fi

ref=${1:-${PENUMBRA_FRESH_REF:-HEAD}}
cache=${PENUMBRA_FRESH_CACHE:-/var/cache/penumbra}
logs=${PENUMBRA_FRESH_LOGS:-/var/log/penumbra/fresh-check}
tmpbase=${PENUMBRA_FRESH_TMP:-/var/tmp}
mirror=${PENUMBRA_FRESH_MIRROR:-http://deb.debian.org/debian}
security_mirror=${PENUMBRA_FRESH_SECURITY_MIRROR:-http://deb.debian.org/debian-security}
suite=bookworm
# What a newcomer has before reading the README. Depends only, no
# Recommends (debootstrap's resolver): install-deps.sh itself installs with
# --no-install-recommends, so it must name everything the build needs.
base_packages=(build-essential cmake git ca-certificates)
base_include=$(IFS=,; echo "${base_packages[*]}")  # a step's child bash gets no arrays

git_repo() { git -c safe.directory="$repo" -C "$repo" "$@"; }
sha=$(git_repo rev-parse --verify --quiet "$ref^{commit}") ||
  die 2 "'$ref' is not a commit of the repository at $repo"
subject=$(git_repo log -1 --format=%s "$sha")

# ---- the base root: bootstrapped once per recipe, then unpacked from a tarball

# Writes the root a newcomer would have after installing Debian 12 and the
# base packages. Its own text is part of the cache key, so editing it (or the
# package list, suite or mirrors) rebuilds the tarball.
bootstrap_root() {  # target
  local target=$1
  mkdir -p "$cache/debootstrap-debs"
  debootstrap --variant=minbase --include="$base_include" \
    --cache-dir="$cache/debootstrap-debs" "$suite" "$target" "$mirror"
  # The sources a Debian 12 installation has, security updates included;
  # debootstrap writes only the one suite it installed from.
  rm -f "$target/etc/apt/sources.list"
  cat >"$target/etc/apt/sources.list.d/debian.sources" <<EOF
Types: deb
URIs: $mirror
Suites: $suite $suite-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: $security_mirror
Suites: $suite-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
  # A daemon that a package's postinst starts would outlive the check and
  # keep its mounts busy; a chroot has no init to start it anyway.
  printf '#!/bin/sh\nexit 101\n' >"$target/usr/sbin/policy-rc.d"
  chmod 755 "$target/usr/sbin/policy-rc.d"
  rm -f "$target"/var/cache/apt/archives/*.deb
}

cache_key=$(
  {
    printf '%s\n' "$suite" minbase "${base_packages[@]}" "$mirror" "$security_mirror"
    dpkg --print-architecture
    declare -f bootstrap_root
  } | sha256sum | cut -c1-12
)
tarball=$cache/fresh-root-$suite-$cache_key.tar.gz

# ---- run state, and the cleanup that must happen however the run ends

mounts_under() {  # deepest first, so nested mounts go before their parents
  awk -v p="$1/" 'index($5, p) == 1 { print $5 }' /proc/self/mountinfo | sort -r
}

# A run killed outright leaves its work folder behind; its mounts went with
# its namespaces, so it is only files. A live run holds the lock in its
# folder (the minute's grace covers one that has not taken it yet).
for old in "$tmpbase"/penumbra-fresh.*/; do
  old=${old%/}
  if [[ -f "$old/lock" && ! -f "$old/keep" && -n "$(find "$old/lock" -mmin +1)" ]] &&
    flock -n "$old/lock" true && [[ -z "$(mounts_under "$old")" ]]; then
    echo "fresh-check: removing $old, left by a run that was killed"
    rm -rf --one-file-system "$old"
  fi
done

stamp=$(date -u +%Y%m%dT%H%M%SZ)
logdir=$logs/$stamp-${sha:0:10}
mkdir -p "$logdir" "$cache"
work=$(mktemp -d "$tmpbase/penumbra-fresh.XXXXXX")
exec 8>"$work/lock"
flock 8
root=$work/root  # or under the tmpfs, below
clone=/root/penumbra  # inside the root: where a newcomer's `git clone` lands
step_pid=""

stop_step() {
  [[ -n "$step_pid" ]] || return 0
  kill -TERM -- "-$step_pid" 2>/dev/null || true
  for _ in 1 2 3 4 5 6 7 8 9 10; do
    kill -0 -- "-$step_pid" 2>/dev/null || break
    sleep 0.5
  done
  kill -KILL -- "-$step_pid" 2>/dev/null || true
  wait "$step_pid" 2>/dev/null || true
  step_pid=""
}

# Anything still running with its root in ours was started by this run (a
# process that left the step's process group); it would keep a mount busy.
kill_chroot_processes() {
  local p
  for p in /proc/[0-9]*; do
    if [[ "$(readlink "$p/root" 2>/dev/null)" == "$root" ]]; then kill -KILL "${p#/proc/}" 2>/dev/null || true; fi
  done
}

cleanup() {
  local status=$?
  trap - EXIT INT TERM HUP
  stop_step
  if [[ -d "$root" ]]; then kill_chroot_processes; fi
  local m
  for _ in 1 2 3; do
    for m in $(mounts_under "$work"); do
      umount "$m" 2>/dev/null || umount -l "$m" 2>/dev/null || true
    done
  done
  if [[ -n "$(mounts_under "$work")" ]]; then
    # Removing a folder with a mount inside would delete what is mounted.
    echo "fresh-check: could not unmount everything under $work; left it in place" >&2
    ((status != 0)) || status=3
  elif [[ "${PENUMBRA_FRESH_KEEP:-0}" == 1 ]]; then
    touch "$work/keep"
    echo "fresh-check: kept $work (PENUMBRA_FRESH_KEEP=1)"
  else
    rm -rf --one-file-system "$work"
  fi
  exit "$status"
}
trap cleanup EXIT
on_signal() {
  echo
  echo "fresh-check: interrupted; cleaning up" >&2
  if [[ -n "${summary:-}" ]]; then echo " interrupted" >>"$summary"; fi
  exit 130
}
trap on_signal INT TERM HUP

# The root, its packages and both builds (about 2.5 GB, 60,000 files) in
# memory when there is room: dpkg's many fsyncs and removing the files again
# cost minutes on a disk, and a tmpfs goes with the namespace however the run
# ends. What is checked is the same either way.
scratch="on disk in $work"
if [[ "${PENUMBRA_FRESH_KEEP:-0}" != 1 && "${PENUMBRA_FRESH_TMPFS:-1}" == 1 ]] &&
  (($(awk '/^MemAvailable:/ { print int($2 / 1048576) }' /proc/meminfo) >= 12)); then
  mkdir "$work/t"
  mount -t tmpfs -o size=8g,mode=0755 fresh-work "$work/t"
  root=$work/t/root
  scratch="in memory (tmpfs)"
fi

# Old runs' logs and .debs no release still ships pile up otherwise.
ls -1dt "$logs"/*/ 2>/dev/null | tail -n +21 | xargs -r rm -rf
find "$cache/apt-archives" "$cache/debootstrap-debs" -name '*.deb' -mtime +60 -delete 2>/dev/null || true

# ---- steps: each in its own session (so it can be stopped as a whole
# group), its output in its own log file, only name and time on screen

summary=$logdir/summary.txt
say() { echo "$*" | tee -a "$summary"; }

duration() { printf '%dm%02ds' $(($1 / 60)) $(($1 % 60)); }

step_log=""
run_step() {  # name, log file name, command...
  local name=$1 t0=$SECONDS status=0
  step_log=$logdir/$2
  shift 2
  printf '  %-34s' "$name" | tee -a "$summary"
  setsid "$@" >"$step_log" 2>&1 </dev/null 8>&- &
  step_pid=$!
  wait "$step_pid" || status=$?
  step_pid=""
  if ((status == 0)); then
    echo " $(duration $((SECONDS - t0)))" | tee -a "$summary"
  else
    echo " $(duration $((SECONDS - t0)))  FAILED (exit $status)" | tee -a "$summary"
  fi
  return "$status"
}

# Says in one line why a README step failed, from its log: which phase
# (install-deps, configure, build, render, tests) and the first error there.
failure_reason() {  # log
  local log=$1 line
  if grep -q '^CMake Error' "$log"; then
    line=$(awk '/^CMake Error/ { on = 1; next } on && /^[^ ]/ { exit } on && NF { printf "%s ", $0; if (++n == 3) exit }' "$log")
    echo "configure: $(echo "$line" | tr -s ' ' | sed 's/^ //; s/ *Possible reasons include: *$//; s/ $//')"
  elif grep -q '^E: ' "$log"; then
    echo "install-deps (apt): $(grep -m1 '^E: ' "$log" | cut -c4-)"
  elif grep -q '^FAILED: ' "$log"; then
    line=$(grep -m1 -E 'error:|Error [0-9]|undefined reference' "$log" || grep -m1 '^FAILED: ' "$log")
    echo "build: $line"
  elif grep -q 'tests failed out of' "$log"; then
    line=$(awk '/The following tests FAILED:/ { on = 1; next } on && NF { sub(/^[ \t]*[0-9]+ - /, ""); printf "%s%s", sep, $0; sep = ", " }' "$log")
    echo "tests: $(grep -m1 'tests failed out of' "$log"): $line"
  else
    line=$(grep -v '^[[:space:]]*$' "$log" | tail -n 1)
    echo "${line:-no output}"
  fi
}

fail() {  # status, step, reason
  echo "---- last lines of $step_log:" >&2
  tail -n 40 "$step_log" >&2
  echo "----" >&2
  say "fresh-check: FAIL at $2: $3 (log: $step_log)" >&2
  exit "$1"
}

# Host-side steps run as functions in a child bash, like the chroot steps
# run as programs, so that every step can be stopped the same way.
export repo cache root suite base_include mirror security_mirror tarball clone sha
export -f bootstrap_root git_repo
host_step() { run_step "$1" "$2" "$BASH" -c "set -euo pipefail; $3"; }
in_root() {  # step name, log file name, command line to run in the clone
  run_step "$1" "$2" chroot "$root" /usr/bin/env -i HOME=/root USER=root LOGNAME=root \
    SHELL=/bin/bash PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    /bin/bash -lc "cd $clone && $3"
}

say "fresh-check: ${sha:0:10} ($ref: $subject)"
say "fresh-check: in a fresh Debian 12 root, $scratch; logs in $logdir"
t_start=$SECONDS

command -v debootstrap >/dev/null || {
  echo "fresh-check: installing debootstrap on this machine"
  { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq debootstrap; } \
    >"$logdir/0-host-debootstrap.log" 2>&1 ||
    die 3 "could not install debootstrap (log: $logdir/0-host-debootstrap.log)"
}

if [[ -f "$tarball" && "${PENUMBRA_FRESH_REBUILD:-0}" != 1 ]]; then
  base_name="base root (cached)"
else
  base_name="base root (debootstrap)"
fi
# The lock keeps two runs from bootstrapping into the same tarball; the
# tarball is written under another name and renamed, so a reader never sees
# half of one. Each run unpacks it afresh: nothing a run installs is kept.
host_step "$base_name" 1-base-root.log '
  exec 9>"$cache/.lock"; flock 9
  if [[ ! -f "$tarball" || "${PENUMBRA_FRESH_REBUILD:-0}" == 1 ]]; then
    bootstrap_root "$root"
    tar -C "$root" --numeric-owner --one-file-system -czf "$tarball.part" .
    rm -f "$cache"/fresh-root-"$suite"-*.tar.gz
    mv "$tarball.part" "$tarball"
    echo "cached the base root as $tarball"
  else
    mkdir "$root"
    tar -C "$root" --numeric-owner -xzf "$tarball"
    echo "unpacked $tarball"
  fi
  cp /etc/resolv.conf "$root/etc/resolv.conf"
' || fail 3 "base root" "could not prepare it: $(grep -v '^[[:space:]]*$' "$step_log" | tail -n 1)"

# /proc, /sys and a small /dev of its own (not the host's: no disks in
# there), /dev/shm for TBB and /dev/pts for apt's dpkg terminal.
mount_root() {
  mount -t proc -o nosuid,nodev,noexec proc "$root/proc"
  mount -t sysfs -o ro,nosuid,nodev,noexec sysfs "$root/sys"
  mount -t tmpfs -o mode=0755,nosuid,size=16m fresh-dev "$root/dev"
  local node
  for node in "null 1 3" "zero 1 5" "full 1 7" "random 1 8" "urandom 1 9" "tty 5 0"; do
    # shellcheck disable=SC2086
    set -- $node
    mknod -m 666 "$root/dev/$1" c "$2" "$3"
  done
  ln -s /proc/self/fd "$root/dev/fd"
  ln -s /proc/self/fd/0 "$root/dev/stdin"
  ln -s /proc/self/fd/1 "$root/dev/stdout"
  ln -s /proc/self/fd/2 "$root/dev/stderr"
  mkdir "$root/dev/pts" "$root/dev/shm"
  mount -t devpts -o newinstance,ptmxmode=0666,mode=0620,gid=5 devpts "$root/dev/pts"
  ln -s pts/ptmx "$root/dev/ptmx"
  mount -t tmpfs -o mode=1777,nosuid,nodev fresh-shm "$root/dev/shm"
  # Downloaded .debs may be kept between runs: dpkg still installs each
  # package afresh, so a missing one still shows; only the download is saved.
  mkdir -p "$cache/apt-archives/partial"
  mount --bind "$cache/apt-archives" "$root/var/cache/apt/archives"
}
step_log=$logdir/1-base-root.log
mount_root >>"$step_log" 2>&1 || fail 3 "mounts" "could not mount /proc, /sys, /dev in the root"

host_step "git clone ${sha:0:10}" 2-clone.log '
  git_repo log -1 --format="%H %s" "$sha"
  git -c safe.directory="$repo" clone --no-checkout --no-hardlinks "$repo" "$root$clone"
  # A commit no branch reaches is not in the clone yet; protocol v2 serves it by name.
  git -C "$root$clone" cat-file -e "$sha^{commit}" 2>/dev/null || git -C "$root$clone" fetch origin "$sha"
  git -C "$root$clone" -c advice.detachedHead=false checkout --detach "$sha"
  # The newcomer has no CUDA, so none may be visible in the root.
  chroot "$root" /bin/sh -c "! command -v nvcc && [ ! -e /usr/local/cuda ]" ||
    { echo "CUDA is visible in the root"; exit 1; }
' || fail 3 "git clone" "$(grep -v '^[[:space:]]*$' "$step_log" | tail -n 1)"

in_root "tools/setup.sh (README 1)" 3-setup.log "tools/setup.sh" ||
  fail 1 "tools/setup.sh" "$(failure_reason "$step_log")"

# The PNG signature: 8 bytes, and more after them.
check_png() {
  local png=$root$clone/out/cornell-box.png
  [[ -f "$png" ]] || { echo "out/cornell-box.png does not exist"; return 1; }
  ls -l "$png"
  (($(stat -c %s "$png") > 8)) || { echo "out/cornell-box.png is empty"; return 1; }
  cmp -s -n 8 "$png" <(printf '\211PNG\r\n\032\n') || { echo "out/cornell-box.png is not a PNG"; return 1; }
  echo "out/cornell-box.png is a PNG of $(stat -c %s "$png") bytes"
}
export -f check_png
host_step "out/cornell-box.png" 4-png.log check_png ||
  fail 1 "tools/setup.sh's image" "$(tail -n 1 "$step_log")"

in_root "tools/test.sh (README 2)" 5-test.log "tools/test.sh" ||
  fail 1 "tools/test.sh" "$(failure_reason "$step_log")"

say "fresh-check: PASS ${sha:0:10} in $(duration $((SECONDS - t_start)))"
