# Sourced by the test scripts: work in a fresh folder, removed when the script exits.
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
