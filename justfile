# whipsim recipes (https://github.com/casey/just). `just --list` shows them all.

# The main job: the bubble-pulse study on the embedded default submarine.
default:
    cargo run --release

# Run the test suite (release profile: the one profile this project builds).
test:
    cargo test --release

# Format check and lints, as CI runs them.
lint:
    cargo fmt --check
    cargo clippy --release --all-targets -- -D warnings

# Benchmarks (side by side in one process, medians and ratios).
bench:
    cargo bench

# Natural frequencies of a hull config (default: the embedded submarine).
modes config="studies/bubble_pulse.toml":
    cargo run --release -- modes --config {{config}}

# Run a config file.
run config:
    cargo run --release -- run --config {{config}}

# Run a study binary: `just study dry_whipping`.
study name:
    cargo run --release --bin {{name}}

# The long fuzz campaign (issue 12): 1e6 mutated configs in process, 0 violations expected.
# `just fuzz 100000` for a shorter one; WHIPSIM_FUZZ_THREADS=2 to use two cores.
fuzz cases="1000000":
    WHIPSIM_FUZZ_CASES={{cases}} cargo run --release --example fuzz
