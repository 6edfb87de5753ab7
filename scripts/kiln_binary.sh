# Sourced by the study and benchmark scripts: sets $kiln to the binary they run, $KILN if given
# (a copy kept apart from rebuilds, for runs of hours), else a fresh release build of this
# checkout (an absolute path, wherever the script then works).
kiln=${KILN:-}
if [ -z "$kiln" ]; then
    kiln_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
    cargo build --release --quiet --manifest-path "$kiln_root/Cargo.toml"
    kiln=$kiln_root/target/release/kiln
fi
