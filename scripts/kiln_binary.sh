# Sourced by the study scripts (from the project root): sets $kiln to the binary they run,
# $KILN if given (a copy kept apart from rebuilds, for runs of hours), else a fresh release build.
kiln=${KILN:-}
if [ -z "$kiln" ]; then
    cargo build --release --quiet
    kiln=target/release/kiln
fi
