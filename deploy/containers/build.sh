#!/usr/bin/env bash
# Builds one container image per mqa component from Debian packages alone (no image
# registry): a root filesystem made by mmdebstrap from the host's Debian apt sources
# (minbase, no recommends, no docs/man/locales), imported with podman, plus the stripped
# binaries from build/bin and the data each component reads (deploy/, simulation/models/,
# deploy/models/).
#
#   deploy/containers/build.sh [--save DIR] [--only NAME[,NAME]] [--tag TAG] [--no-cache]
#
# Images (localhost/NAME:TAG, TAG default "latest"; the git commit is in a label):
#   mqa-sim (sim base), mqa-ur-driver, mqa-graph-store, mqa-qa, mqa-discovery (DDS base),
#   mqa-perception, mqa-planner, mqa-cli (the `mqa` command; torch base).
# Three base root filesystems are shared between them:
#   dds    Fast DDS + yaml-cpp + urdfdom + SQLite: the DDS-only runtime
#   sim    dds + Simbody + OSMesa
#   torch  dds + sim + libtorch (+ OpenCV): perception, planner and the `mqa` CLI (which
#          links every library of the tree)
# Each base's package list is what the binaries on it load (ldd -> dpkg -S), pinned to the
# versions installed on this host by deploy/install-deps.sh (dpkg-query). A pinned version
# the mirror no longer carries (a superseded security update) is reported and taken at the
# mirror's version instead (MQA_PIN_STRICT=1: fail instead). The tarballs are cached under
# build/containers/cache/, keyed by suite, sources, package list and options, so a second
# run only adds the binaries (seconds).
#
# --save DIR writes DIR/mqa-images.tar (every image, layers shared; `podman load -i` it on a
# machine with no registry) and DIR/mqa-images.txt (names and sizes).
#
# Needs root, podman (4.3), mmdebstrap, binutils (strip). In sandboxes where crun cannot
# set rlimits, set CONTAINERS_CONF=deploy/containers/containers.conf (see README).
# Environment: MQA_BIN_DIR (default build/bin), MQA_CONTAINER_WORK (build/containers),
# MQA_APT_SOURCES (a sources file; default the host's Debian entries).
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
bin_dir=${MQA_BIN_DIR:-$root/build/bin}
work=${MQA_CONTAINER_WORK:-$root/build/containers}
cache=$work/cache
tag=latest
save_dir=""
only=""
use_cache=1

usage() { sed -n '2,30p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --save) save_dir=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --tag) tag=$2; shift 2 ;;
    --no-cache) use_cache=0; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "build.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done

t_start=$(date +%s.%N)
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }
log() { echo "build.sh [$(since "$t_start") s] $*"; }
die() { echo "build.sh: $*" >&2; exit 1; }

[ "$(id -u)" -eq 0 ] || die "needs root (mmdebstrap and podman image storage)"
for tool in podman mmdebstrap strip dpkg-query apt-cache sha256sum; do
  command -v "$tool" >/dev/null || die "missing '$tool' (apt-get install podman mmdebstrap binutils)"
done

# name|base|binary|default command (relative paths are under /opt/mqa)
components=(
  "sim|sim|mqa-sim-node|mqa-sim-node --config deploy/sim.yaml"
  "ur-driver|dds|mqa-ur-driver-node|mqa-ur-driver-node --config deploy/ur_driver.yaml"
  "graph-store|dds|mqa-graph-store-node|mqa-graph-store-node --config deploy/graph_store.yaml"
  "qa|dds|mqa-qa-node|mqa-qa-node --config deploy/qa.yaml"
  "perception|torch|mqa-perception-node|mqa-perception-node --config deploy/perception.yaml"
  "planner|torch|mqa-planner-node|mqa-planner-node --config deploy/planner.yaml"
  "cli|torch|mqa|mqa --help"
  "discovery|dds|/usr/bin/fast-discovery-server|mqa-discovery-server"
)
# The binaries whose libraries make up each base (a base includes the ones before it).
declare -A base_binaries=(
  [dds]="mqa-ur-driver-node mqa-graph-store-node mqa-qa-node /usr/bin/fast-discovery-server"
  [sim]="mqa-sim-node"
  [torch]="mqa-perception-node mqa-planner-node mqa"
)
declare -A base_parent=([dds]="" [sim]=dds [torch]=sim)
bases=(dds sim torch)

wanted() {  # wanted NAME: is NAME selected by --only?
  [ -z "$only" ] && return 0
  [[ ",$only," == *",$1,"* ]]
}

source_path() {
  case "$1" in /*) echo "$1" ;; *) echo "$bin_dir/$1" ;; esac
}
binary_path() {  # the stripped copy this run works from (build/bin may be rebuilt meanwhile)
  echo "$work/stripped/$(basename "$1")"
}

# --- 1. the binaries must exist (this script never builds the tree); strip a copy of each
# at once, so the libraries analysed and the binaries shipped are the same files.
mkdir -p "$work/stripped"
for binary in $(printf '%s\n' "${base_binaries[@]}" | tr ' ' '\n' | sort -u); do
  f=$(source_path "$binary")
  [ -x "$f" ] || die "missing $f: build it first (cmake --build build --target $binary)"
  strip --strip-unneeded -o "$(binary_path "$binary").tmp" "$f" 2>"$work/strip.err" ||
    die "cannot strip $f (being rebuilt? run again): $(cat "$work/strip.err")"
  mv "$(binary_path "$binary").tmp" "$(binary_path "$binary")"
done
log "stripped $(ls "$work/stripped" | wc -l) binaries from $bin_dir"

# --- 2. apt sources: the host's Debian entries
suite=$(. /etc/os-release && echo "$VERSION_CODENAME")
mkdir -p "$cache" "$work"
sources=$work/debian.sources
if [ -n "${MQA_APT_SOURCES:-}" ]; then
  cp "$MQA_APT_SOURCES" "$sources"
elif [ -f /etc/apt/sources.list.d/debian.sources ]; then
  cp /etc/apt/sources.list.d/debian.sources "$sources"
else
  grep -hE '^deb .*(debian\.org|/debian)' /etc/apt/sources.list /etc/apt/sources.list.d/*.list \
    2>/dev/null >"$sources" || true
fi
[ -s "$sources" ] || die "no Debian apt sources found (set MQA_APT_SOURCES=FILE)"

# --- 3. package lists: what the binaries load, pinned to the host's versions
# Which Debian package owns each shared library a binary loads: ldd once per binary, then
# one grep over dpkg's file lists (/usr-merged paths are tried both ways).
all_binaries=()
for base in "${bases[@]}"; do
  for binary in ${base_binaries[$base]}; do all_binaries+=("$(binary_path "$binary")"); done
done
declare -A bin_libs lib_owner by_path
for f in "${all_binaries[@]}"; do
  out=$(ldd "$f")
  if grep -q 'not found' <<<"$out"; then die "$f: $(grep 'not found' <<<"$out" | tr '\n' ' ')"; fi
  bin_libs[$f]=$(awk '/=> \// { print $3 }' <<<"$out" | tr '\n' ' ')
done
mapfile -t libs < <(printf '%s\n' ${bin_libs[@]} | sort -u)
mapfile -t reals < <(readlink -f "${libs[@]}")
for i in "${!libs[@]}"; do
  l=${libs[$i]} r=${reals[$i]}
  printf '%s\n' "$l" "$r" "${l#/usr}" "/usr$l" "${r#/usr}" "/usr$r"
done | sort -u >"$work/libs.txt"
while IFS= read -r line; do
  by_path[${line#*: }]=${line%%: *}
done < <(grep -F -x -f "$work/libs.txt" /var/lib/dpkg/info/*.list |
         sed -E 's|^/var/lib/dpkg/info/([^:]+)(:[a-z0-9]+)?\.list:(.*)$|\1: \3|')
for i in "${!libs[@]}"; do
  l=${libs[$i]} r=${reals[$i]}
  for p in "$l" "$r" "${l#/usr}" "/usr$l" "${r#/usr}" "/usr$r"; do
    if [ -n "${by_path[$p]:-}" ]; then lib_owner[$l]=${by_path[$p]}; break; fi
  done
  [ -n "${lib_owner[$l]:-}" ] || die "$l belongs to no Debian package"
done
packages_of() {  # the Debian packages owning the shared libraries FILE loads
  local lib
  for lib in ${bin_libs[$1]}; do echo "${lib_owner[$lib]}"; done
}

declare -A base_pkgs base_pins base_key base_image
all_pkgs=""
for base in "${bases[@]}"; do
  pkgs=""
  b=$base
  while [ -n "$b" ]; do
    for binary in ${base_binaries[$b]}; do
      pkgs+=" $(packages_of "$(binary_path "$binary")" | tr '\n' ' ')"
    done
    b=${base_parent[$b]}
  done
  base_pkgs[$base]=$(echo "$pkgs" | tr ' ' '\n' | grep -v '^$' | sort -u | tr '\n' ' ')
  all_pkgs+=" ${base_pkgs[$base]}"
done
all_pkgs=$(echo "$all_pkgs" | tr ' ' '\n' | grep -v '^$' | sort -u | tr '\n' ' ')
# Installed versions and priorities, and the versions the mirror carries (one call each).
declare -A host_version on_mirror
while read -r p v; do
  host_version[$p]=$v
done < <(dpkg-query -W -f='${Package} ${Version}\n' $all_pkgs)
while IFS='|' read -r p v src; do
  p=${p// /}; v=${v// /}
  [[ "$src" == *Packages* ]] && on_mirror["$p=$v"]=1
done < <(apt-cache madison $all_pkgs)
# The essential set and what it depends on are installed first, at the mirror's version:
# pinning one of them below that would be a downgrade apt refuses, so they are not pinned.
declare -A essential
for p in $(apt-cache depends --recurse --important --no-recommends --no-suggests \
             --no-conflicts --no-breaks --no-replaces --no-enhances \
             $(dpkg-query -W -f='${Package} ${Essential}\n' | awk '$2 == "yes" { print $1 }') |
           grep -v '^[ <]' | sort -u); do
  essential[$p]=1
done
unavailable=()
for base in "${bases[@]}"; do
  pins=()
  for p in ${base_pkgs[$base]}; do
    [ -n "${essential[$p]:-}" ] && continue
    v=${host_version[$p]}
    if [ -n "${on_mirror[$p=$v]:-}" ]; then
      pins+=("$p=$v")
    else
      [ "${MQA_PIN_STRICT:-0}" = 1 ] && die "$p=$v (installed here) is not on the mirror any more"
      unavailable+=("$p=$v")
      pins+=("$p")
    fi
  done
  base_pins[$base]="${pins[*]}"
done
if [ ${#unavailable[@]} -gt 0 ]; then
  log "not on the mirror any more, taken at the mirror's version instead:" \
    "$(printf '%s\n' "${unavailable[@]}" | sort -u | tr '\n' ' ')"
fi

mmdebstrap_opts=(
  --variant=minbase
  --aptopt='APT::Install-Recommends "false"'
  --aptopt='APT::Install-Suggests "false"'
  --dpkgopt='path-exclude=/usr/share/man/*'
  --dpkgopt='path-exclude=/usr/share/doc/*'
  --dpkgopt='path-include=/usr/share/doc/*/copyright'
  --dpkgopt='path-exclude=/usr/share/info/*'
  --dpkgopt='path-exclude=/usr/share/locale/*'
  --dpkgopt='path-include=/usr/share/locale/locale.alias'
  --dpkgopt='path-exclude=/usr/share/lintian/*'
  --dpkgopt='path-exclude=/usr/share/bug/*'
)

# --- 4. base root filesystems (cached tarballs) imported as podman images
installed_list() {  # installed_list TARBALL: pkg=version of every package in it
  tar -xOf "$1" ./var/lib/dpkg/status |
    awk '/^Package:/ { p = $2 } /^Version:/ { v = $2 } /^Status:.* installed$/ { ok = 1 }
         /^$/ { if (ok) print p "=" v; ok = 0 } END { if (ok) print p "=" v }'
}
for f in "$cache"/*.tar; do  # tarballs of older runs
  [ -s "$f" ] && [ ! -s "$f.installed" ] && installed_list "$f" >"$f.installed"
done
for base in "${bases[@]}"; do
  key=$( { echo "$suite"; cat "$sources"; printf '%s\n' "${mmdebstrap_opts[@]}";
           echo "${base_pins[$base]}" | tr ' ' '\n'; } | sha256sum | cut -c1-16)
  base_key[$base]=$key
  image=localhost/mqa-base-$base:$key
  base_image[$base]=$image
  needed=0
  for entry in "${components[@]}"; do
    IFS='|' read -r name b _ <<<"$entry"
    [ "$b" = "$base" ] && wanted "$name" && needed=1
  done
  [ $needed -eq 1 ] || continue
  tarball=$cache/$base-$key.tar
  if [ $use_cache -eq 1 ] && podman image exists "$image"; then
    log "base $base: $image (cached image)"
    continue
  fi
  # The binaries now load a few more packages than a cached base has (a new library in the
  # tree): add them in one apt layer on that base instead of a new rootfs.
  if [ $use_cache -eq 1 ] && [ ! -s "$tarball" ]; then
    older="" extra_pins=""
    for f in $(ls -t "$cache/$base"-*.tar.installed 2>/dev/null); do
      [ -s "${f%.installed}" ] || continue
      # usable if every pin is installed there, or its package not installed at all
      extra_pins=$(awk 'NR == FNR { have[$1] = 1; split($1, pv, "="); name[pv[1]] = 1; next }
        { split($1, pv, "=") }
        (pv[2] == "" && pv[1] in name) || $1 in have { next }
        pv[1] in name { bad = 1 } { print }
        END { exit bad }' "$f" <(printf '%s\n' ${base_pins[$base]}) | tr '\n' ' ') || continue
      older=$f; break
    done
    if [ -n "$older" ]; then
      okey=${older%.tar.installed}; okey=${okey##*-}
      oimage=localhost/mqa-base-$base:$okey
      podman image exists "$oimage" || podman import --quiet \
        --change 'ENV PATH=/usr/local/bin:/usr/bin:/bin' --change 'ENV LANG=C.UTF-8' \
        "${older%.installed}" "$oimage" >/dev/null
      log "base $base: $oimage + apt layer: $extra_pins"
      t=$(now)
      mkdir -p "$work/extend-$base"
      printf '%s\n' "FROM $oimage" \
        "RUN apt-get update -q && apt-get install -y -q --no-install-recommends $extra_pins && apt-get clean && rm -rf /var/lib/apt/lists/*" \
        >"$work/extend-$base/Containerfile"
      podman build --quiet -t "$image" "$work/extend-$base" >"$work/extend-$base.log" 2>&1 ||
        { tail -20 "$work/extend-$base.log" >&2; die "apt layer failed for base $base"; }
      log "base $base: $image in $(since "$t") s"
      continue
    fi
  fi
  if [ $use_cache -eq 0 ] || [ ! -s "$tarball" ]; then
    n=$(echo "${base_pins[$base]}" | wc -w)
    log "base $base: mmdebstrap $suite, $n pinned packages (log: $work/mmdebstrap-$base.log)"
    t=$(now)
    if ! mmdebstrap "${mmdebstrap_opts[@]}" --include="$(echo "${base_pins[$base]}" | tr ' ' ',')" \
        "$suite" "$tarball.partial.tar" "$sources" >"$work/mmdebstrap-$base.log" 2>&1; then
      tail -20 "$work/mmdebstrap-$base.log" >&2
      rm -f "$tarball.partial.tar"
      die "mmdebstrap failed for base $base (log: $work/mmdebstrap-$base.log)"
    fi
    mv "$tarball.partial.tar" "$tarball"
    installed_list "$tarball" >"$tarball.installed"
    log "base $base: rootfs $(du -m "$tarball" | cut -f1) MB in $(since "$t") s"
  else
    log "base $base: cached rootfs $tarball"
  fi
  t=$(now)
  podman import --quiet --change 'ENV PATH=/usr/local/bin:/usr/bin:/bin' \
    --change 'ENV LANG=C.UTF-8' "$tarball" "$image" >/dev/null
  log "base $base: imported $image in $(since "$t") s"
done

# --- 5. component images: the base + data + one stripped binary
ctx=$work/context
rm -rf "$ctx"
mkdir -p "$ctx/bin" "$ctx/simulation"
# Data every component may read: configuration, QoS XML, launch files, models, the URDF.
cp -a "$root/deploy" "$ctx/deploy"
rm -rf "$ctx/deploy/containers" "$ctx/deploy/security/certs"
cp -a "$root/simulation/models" "$ctx/simulation/models"
cat >"$ctx/bin/mqa-discovery-server" <<'EOF'
#!/bin/sh
# fast-discovery-server ignores SIGTERM (what podman and Kubernetes send to stop a
# container): run it as a child and turn SIGTERM into the SIGINT it obeys.
# Arguments go to the server; default: server 0 on every address, port 11811.
[ $# -gt 0 ] || set -- -i 0 -l 0.0.0.0 -p 11811
fast-discovery-server "$@" &
pid=$!
trap 'kill -INT $pid' TERM INT
wait $pid
trap - TERM INT
wait $pid
EOF
chmod 755 "$ctx/bin/mqa-discovery-server"
commit=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)

built=()
for entry in "${components[@]}"; do
  IFS='|' read -r name base binary cmd <<<"$entry"
  wanted "$name" || continue
  t=$(now)
  cp "$(binary_path "$binary")" "$ctx/bin/"
  extra=""
  [ "$name" = discovery ] && extra="COPY bin/mqa-discovery-server /usr/local/bin/"
  cmd_json=$(printf '"%s",' $cmd)
  cat >"$ctx/Containerfile.$name" <<EOF
FROM ${base_image[$base]}
COPY deploy /opt/mqa/deploy
COPY simulation /opt/mqa/simulation
COPY bin/$(basename "$binary") /usr/local/bin/
$extra
ENV MQA_SOURCE_DIR=/opt/mqa
WORKDIR /opt/mqa
LABEL org.opencontainers.image.title="mqa-$name" org.opencontainers.image.revision="$commit" \
      mqa.base="mqa-base-$base:${base_key[$base]}"
CMD [${cmd_json%,}]
EOF
  podman build --quiet -f "$ctx/Containerfile.$name" -t "localhost/mqa-$name:$tag" \
    "$ctx" >"$work/build-$name.log" 2>&1 ||
    { cat "$work/build-$name.log" >&2; die "podman build failed for mqa-$name"; }
  # Every library the binary loads must resolve inside the image.
  if missing=$(podman run --rm --network=none "localhost/mqa-$name:$tag" \
      ldd "/usr/local/bin/$(basename "$binary")" 2>&1 | grep 'not found'); then
    die "mqa-$name: unresolved libraries: $missing"
  fi
  log "image mqa-$name:$tag ($commit) in $(since "$t") s"
  built+=("localhost/mqa-$name:$tag")
done

# Earlier builds of these images, now untagged (our label only).
podman image prune -f --filter label=mqa.base >/dev/null 2>&1 || true

# --- 6. sizes and a start time per image
echo
printf '%-34s %10s %10s  %s\n' IMAGE SIZE "START (s)" BASE
for image in "${built[@]}"; do
  size=$(podman image inspect --format '{{.Size}}' "$image")
  base=$(podman image inspect --format '{{index .Labels "mqa.base"}}' "$image")
  t=$(now)
  podman run --rm --network=none "$image" true
  printf '%-34s %7d MB %10s  %s\n' "$image" $((size / 1000000)) "$(since "$t")" "$base"
done
for base in "${bases[@]}"; do
  image=${base_image[$base]}
  podman image exists "$image" || continue
  printf '%-34s %7d MB %10s  %s\n' "mqa-base-$base" \
    $(($(podman image inspect --format '{{.Size}}' "$image") / 1000000)) "" "$image"
done
echo

if [ -n "$save_dir" ]; then
  mkdir -p "$save_dir"
  t=$(now)
  podman save --quiet --multi-image-archive -o "$save_dir/mqa-images.tar.tmp" "${built[@]}"
  mv "$save_dir/mqa-images.tar.tmp" "$save_dir/mqa-images.tar"
  podman images --filter reference='localhost/mqa-*' >"$save_dir/mqa-images.txt"
  log "saved ${#built[@]} images to $save_dir/mqa-images.tar ($(du -m "$save_dir/mqa-images.tar" | cut -f1) MB) in $(since "$t") s; load with: podman load -i $save_dir/mqa-images.tar"
fi
log "done in $(since "$t_start") s"
