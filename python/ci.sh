#!/usr/bin/env bash
# The Python package: install its test dependencies from PyPI, build and install it
# (`pip install ./python`, maturin + pyo3), build the `endonav` CLI the tests compare
# against (the default features and `onnx`: the ONNX-policy tests run it), run pytest.
# Works from a fresh clone with the Rust toolchain and CPython >= 3.9 + pip.
#
#   bash python/ci.sh            # from the repository root (or anywhere)
#
# Environment: PYTHON (default python3); ENDONAV_PY_PROFILE=dev builds the extension in the
# dev profile (what .ci/run does, sharing the tests' build; the default is a release build, as
# a user's `pip install ./python`); CARGO_TARGET_DIR is respected by both builds.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
PY="${PYTHON:-python3}"

"$PY" -m pip install --quiet --disable-pip-version-check \
    "maturin>=1.5,<2" "gymnasium>=1.0" numpy "minari[create,hdf5]>=0.5" h5py pillow onnx magpylib pytest
if [ -n "${ENDONAV_PY_PROFILE:-}" ]; then
    export MATURIN_PEP517_ARGS="--profile ${ENDONAV_PY_PROFILE}"
fi
"$PY" -m pip install --quiet --disable-pip-version-check "$root/python"

cargo build --quiet --features onnx --bin endonav \
    --manifest-path "$root/Cargo.toml"
target_dir="$(cargo metadata --format-version 1 --no-deps --manifest-path "$root/Cargo.toml" \
    | "$PY" -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')"
export ENDONAV_BIN="$target_dir/debug/endonav"

cd "$here/tests"
"$PY" -m pytest -q -p no:cacheprovider .
