//! The long fuzz campaign of issue 12 (`just fuzz`): the harness of `tests/fuzz_harness/mod.rs` for
//! `WHIPSIM_FUZZ_CASES` cases (default 1 000 000) on `WHIPSIM_FUZZ_THREADS` threads (default
//! 1), in process: mutated configs through validation, set-up and a short simulation. Prints
//! progress and the tally; exits 1 on the first violation, with the config that broke it.

#[path = "../tests/fuzz_harness/mod.rs"]
mod harness;

use std::sync::Arc;
use std::time::Instant;

fn main() {
    let env = |name: &str, default: u64| {
        std::env::var(name)
            .ok()
            .and_then(|s| s.parse::<u64>().ok())
            .unwrap_or(default)
    };
    let total = env("WHIPSIM_FUZZ_CASES", 1_000_000);
    let threads = env("WHIPSIM_FUZZ_THREADS", 1).max(1);
    let seed = env("WHIPSIM_FUZZ_SEED", 2026);
    let chunk = 10_000u64;
    let tally = Arc::new(harness::Tally::default());
    let started = Instant::now();
    let next = Arc::new(std::sync::atomic::AtomicU64::new(0));
    let handles: Vec<_> = (0..threads)
        .map(|_| {
            let tally = tally.clone();
            let next = next.clone();
            std::thread::spawn(move || -> Result<(), String> {
                loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let done = k * chunk;
                    if done >= total {
                        return Ok(());
                    }
                    let n = chunk.min(total - done);
                    harness::fuzz(n, seed.wrapping_mul(1_000_003).wrapping_add(k), &tally)?;
                    let elapsed = started.elapsed().as_secs_f64();
                    let cases = tally.cases.load(std::sync::atomic::Ordering::Relaxed);
                    eprintln!(
                        "{} — {:.0} s, {:.0} cases/s",
                        tally.line(),
                        elapsed,
                        cases as f64 / elapsed
                    );
                }
            })
        })
        .collect();
    let mut failed = false;
    for h in handles {
        match h.join() {
            Ok(Ok(())) => {}
            Ok(Err(violation)) => {
                eprintln!("VIOLATION: {violation}");
                failed = true;
            }
            Err(_) => {
                eprintln!("VIOLATION: a fuzz thread panicked outside the harness");
                failed = true;
            }
        }
    }
    let elapsed = started.elapsed().as_secs_f64();
    println!(
        "fuzz: {} in {:.1} s ({:.0} cases/s), {} violation(s)",
        tally.line(),
        elapsed,
        tally.cases.load(std::sync::atomic::Ordering::Relaxed) as f64 / elapsed,
        usize::from(failed)
    );
    if failed {
        std::process::exit(1);
    }
}
