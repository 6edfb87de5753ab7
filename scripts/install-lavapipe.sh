#!/usr/bin/env bash
# Installs Mesa's lavapipe (a Vulkan driver that runs on the CPU) and the Vulkan loader, from
# Mesa 24 or later where it can be had: lavapipe 22.3 (Debian 12's own) runs kiln's drums about
# 2.4x slower than Mesa 25 (docs/ARCHITECTURE.md, "Measured speed").
#
#   Debian 12 (bookworm): from bookworm-backports, whose sources entry is derived from the
#     system's own apt sources (same mirror, same keyring; no address is typed here);
#   Ubuntu 24.04 and later, Debian 13 and later: the distribution's own (already >= 24);
#   otherwise, or when backports cannot be reached: the distribution's own, with a line saying so.
#
# Runs as root, or through sudo where there is one. Does nothing when a lavapipe >= 24 is
# installed already. KILN_LAVAPIPE_STOCK=1 installs the distribution's own driver only.
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive

say() { echo "install-lavapipe: $*" >&2; }

if ! command -v apt-get >/dev/null; then
    say "no apt-get here; install Mesa's Vulkan drivers (lavapipe, Mesa >= 24) and the Vulkan loader with this system's package manager"
    exit 1
fi
SUDO=""
if [ "$(id -u)" != 0 ]; then
    if command -v sudo >/dev/null; then SUDO=sudo; else
        say "needs root (or sudo) to install packages"; exit 1
    fi
fi

# The installed lavapipe's Mesa major version, or 0.
installed_major() {
    local v
    v=$(dpkg-query -W -f='${Status} ${Version}\n' mesa-vulkan-drivers 2>/dev/null \
        | awk '$3 == "installed" { print $4 }') || v=""
    [ -n "$v" ] || { echo 0; return; }
    v=${v#*:}
    echo "${v%%.*}"
}
# The major version apt would install, or 0.
candidate_major() {
    local v
    v=$(apt-cache policy "$@" mesa-vulkan-drivers 2>/dev/null | awk '/Candidate:/ { print $2 }') || v=""
    case "$v" in ""|"(none)") echo 0; return ;; esac
    v=${v#*:}
    echo "${v%%.*}"
}
have_loader() { ldconfig -p 2>/dev/null | grep -c 'libvulkan\.so\.1' >/dev/null; }

if [ "$(installed_major)" -ge 24 ] && have_loader && [ -z "${KILN_LAVAPIPE_STOCK:-}" ]; then
    say "lavapipe $(dpkg-query -W -f='${Version}' mesa-vulkan-drivers) is installed"
    exit 0
fi

. /etc/os-release
codename=${VERSION_CODENAME:-}
$SUDO apt-get update -qq

# Writes a deb822 sources entry for "<codename>-backports" built from the entry that carries
# the release itself (its URIs, components and keyring), from either source format.
derive_backports_entry() {
    local out=$1 entry=""
    local f
    for f in /etc/apt/sources.list.d/*.sources; do
        [ -f "$f" ] || continue
        entry=$(awk -v want="$codename" '
            BEGIN { RS = ""; FS = "\n" }
            {
                types = uris = comps = signed = ""; hit = 0
                for (i = 1; i <= NF; i++) {
                    line = $i
                    if (line ~ /^#/) continue
                    split(line, kv, ":[ \t]*")
                    key = kv[1]; val = substr(line, length(key) + 2); sub(/^[ \t]+/, "", val)
                    if (key == "Types") types = val
                    else if (key == "URIs") uris = val
                    else if (key == "Components") comps = val
                    else if (key == "Signed-By") signed = val
                    else if (key == "Suites") { n = split(val, s, /[ \t]+/); for (j = 1; j <= n; j++) if (s[j] == want) hit = 1 }
                    else if (key == "Enabled" && val == "no") hit = -100
                }
                if (hit == 1 && types ~ /(^| )deb( |$)/ && uris != "") {
                    printf "Types: deb\nURIs: %s\nSuites: %s-backports\nComponents: %s\n", uris, want, comps
                    if (signed != "") printf "Signed-By: %s\n", signed
                    exit
                }
            }' "$f")
        [ -n "$entry" ] && break
    done
    if [ -z "$entry" ] && [ -f /etc/apt/sources.list ]; then
        # One-line format: "deb [opts] URI SUITE COMPONENTS..."
        entry=$(awk -v want="$codename" '
            $1 == "deb" {
                i = 2; opts = ""
                if ($2 ~ /^\[/) { while ($i !~ /\]$/) { opts = opts " " $i; i++ } opts = opts " " $i; i++ }
                if ($(i + 1) == want) {
                    comps = ""; for (j = i + 2; j <= NF; j++) comps = comps " " $j
                    printf "deb%s %s %s-backports%s\n", opts, $i, want, comps
                    exit
                }
            }' /etc/apt/sources.list)
        [ -n "$entry" ] && out=${out%.sources}.list
    fi
    [ -n "$entry" ] || return 1
    printf '# Added by kiln scripts/install-lavapipe.sh: Mesa >= 24 for lavapipe.\n%s\n' "$entry" \
        | $SUDO tee "$out" >/dev/null
    echo "$out"
}

target=()
if [ -z "${KILN_LAVAPIPE_STOCK:-}" ] && [ "$(candidate_major)" -lt 24 ]; then
    if [ "${ID:-}" = debian ] && [ -n "$codename" ]; then
        if apt-cache policy 2>/dev/null | grep -c " $codename-backports/" >/dev/null; then
            written=""
        else
            written=$(derive_backports_entry /etc/apt/sources.list.d/kiln-backports.sources) || written=""
            if [ -z "$written" ]; then
                say "found no apt source for $codename to derive $codename-backports from"
            else
                $SUDO apt-get update -qq || true
            fi
        fi
        if [ "$(candidate_major -t "$codename-backports")" -ge 24 ]; then
            target=(-t "$codename-backports")
        elif [ -n "$written" ]; then
            say "$codename-backports could not be reached (or has no Mesa >= 24); removing $written"
            $SUDO rm -f "$written"
            $SUDO apt-get update -qq || true
        fi
    fi
    if [ ${#target[@]} = 0 ]; then
        say "no Mesa >= 24 available here: installing the distribution's lavapipe ($(apt-cache policy mesa-vulkan-drivers | awk '/Candidate:/ { print $2 }')), which runs kiln about 2.4x slower"
    fi
fi

$SUDO apt-get install -y --no-install-recommends "${target[@]}" mesa-vulkan-drivers libvulkan1
say "lavapipe $(dpkg-query -W -f='${Version}' mesa-vulkan-drivers) installed${target:+ from ${target[1]}}"
