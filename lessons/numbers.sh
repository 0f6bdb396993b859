#!/bin/sh
# Measures every number the texts quote (lessons/numbers.toml says which, and where) and writes
# the measurements into the texts, as pictures.sh remakes the pictures. Run it after a change
# that moves a number; `cargo test --release --test numbers` fails until it is run.
set -eu
cd "$(dirname "$0")/.."
UPDATE_NUMBERS=1 cargo test --release --test numbers -- --nocapture every_quoted_number
