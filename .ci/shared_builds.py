"""Fails when the Python extension's build would compile a crate that `cargo test` already
compiled again with other features (Cargo.toml's build-sharing block keeps them equal): the
extension then rebuilds the whole shared stack (nalgebra, parry, rapier, ...) in CI."""

import subprocess
import sys


def features(*args):
    out = subprocess.run(
        ["cargo", "tree", "-e", "normal,build", "--format", "{p}|{f}", "--prefix", "none", *args],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    crates = {}
    for line in out.splitlines():
        if "|" not in line:
            continue
        name, feats = line.split("|", 1)
        name = name.replace(" (*)", "").replace(" (proc-macro)", "").strip()
        if not name.startswith("endonav"):
            crates.setdefault(name, set()).add(feats.replace(" (*)", "").strip())
    return crates


tests = features("-p", "endonav", "-e", "dev")
python = features("-p", "endonav-py")
differ = [
    f"{name}: the tests build {sorted(tests[name])}, the extension {sorted(feats)}"
    for name, feats in sorted(python.items())
    if name in tests and not feats <= tests[name]
]
if differ:
    print("error: crates the Python extension shares with the tests, with other features", file=sys.stderr)
    print("(turn them on in Cargo.toml's build-sharing block):", file=sys.stderr)
    print("\n".join(differ), file=sys.stderr)
    sys.exit(1)
print(f"the Python extension shares {sum(n in tests for n in python)} crates with the tests' build")
