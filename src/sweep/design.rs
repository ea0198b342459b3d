//! The design: which combinations of parameter values are the points. A full grid (every
//! combination, the first parameter varying slowest) or a Latin hypercube (McKay, Beckman &
//! Conover 1979, *Technometrics* 21(2): each parameter's range cut into `n` equal strata, one
//! sample per stratum, the strata paired by independent random permutations).
//!
//! The hypercube draws from a SplitMix64 generator (Steele, Lea & Flood 2014) seeded by the
//! sweep's seed: the same seed gives the same points on every machine (integer arithmetic and
//! one correctly rounded division per sample).

use super::error::SweepError;
use super::file::Interval;
use super::levels::{format_number, Levels};

/// The value and label one parameter takes at one point.
pub type Choice = (toml::Value, String);

/// SplitMix64: a small, well-mixed 64-bit generator.
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator from `seed`.
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1), 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform integer in 0..n (n > 0), without modulo bias.
    pub fn below(&mut self, n: u64) -> u64 {
        let zone = u64::MAX - (u64::MAX % n);
        loop {
            let r = self.next_u64();
            if r < zone {
                return r % n;
            }
        }
    }

    /// A random permutation of 0..n (Fisher–Yates).
    pub fn permutation(&mut self, n: usize) -> Vec<usize> {
        let mut p: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            let j = self.below(i as u64 + 1) as usize;
            p.swap(i, j);
        }
        p
    }
}

/// Every combination of the levels (all discrete), the first parameter varying slowest.
pub fn grid(levels: &[Levels]) -> Result<Vec<Vec<Choice>>, SweepError> {
    let mut lists: Vec<&Vec<Choice>> = Vec::new();
    for (i, l) in levels.iter().enumerate() {
        match l {
            Levels::Discrete(v) => lists.push(v),
            Levels::Continuous(_) => {
                return Err(SweepError::invalid(
                    format!("parameter[{i}].interval"),
                    "given",
                    "a grid needs discrete values (`values`, `linear`, `log`); intervals go with design = \"latin_hypercube\"",
                ))
            }
        }
    }
    let total = lists
        .iter()
        .try_fold(1usize, |n, l| n.checked_mul(l.len()))
        .filter(|&n| n <= 1_000_000)
        .ok_or_else(|| {
            SweepError::invalid(
                "parameter",
                lists
                    .iter()
                    .map(|l| l.len().to_string())
                    .collect::<Vec<_>>()
                    .join(" × "),
                "more than 1 000 000 grid points",
            )
        })?;
    let mut points = Vec::with_capacity(total);
    for k in 0..total {
        let mut rest = k;
        let mut point = vec![(toml::Value::Boolean(false), String::new()); lists.len()];
        for (j, l) in lists.iter().enumerate().rev() {
            point[j] = l[rest % l.len()].clone();
            rest /= l.len();
        }
        points.push(point);
    }
    Ok(points)
}

fn interval_value(interval: &Interval, u: f64) -> f64 {
    if interval.log {
        (interval.min.ln() + u * (interval.max.ln() - interval.min.ln())).exp()
    } else {
        interval.min + u * (interval.max - interval.min)
    }
}

/// A Latin hypercube of `samples` points. Continuous parameters take one uniform sample in
/// each of `samples` strata of their interval; a discrete list of m values is stratified the
/// same way over its indices (stratum k takes value ⌊k·m/samples⌋).
pub fn latin_hypercube(
    levels: &[Levels],
    samples: usize,
    seed: u64,
) -> Result<Vec<Vec<Choice>>, SweepError> {
    if samples == 0 || samples > 1_000_000 {
        return Err(SweepError::invalid(
            "sweep.samples",
            samples,
            "a Latin hypercube needs 1 to 1 000 000 samples",
        ));
    }
    let mut rng = SplitMix64::new(seed);
    let mut columns: Vec<Vec<Choice>> = Vec::with_capacity(levels.len());
    for l in levels {
        let perm = rng.permutation(samples);
        let column = match l {
            Levels::Continuous(interval) => perm
                .iter()
                .map(|&stratum| {
                    let u = (stratum as f64 + rng.next_f64()) / samples as f64;
                    let x = interval_value(interval, u);
                    (toml::Value::Float(x), format_number(x))
                })
                .collect(),
            Levels::Discrete(values) => perm
                .iter()
                .map(|&stratum| values[stratum * values.len() / samples].clone())
                .collect(),
        };
        columns.push(column);
    }
    Ok((0..samples)
        .map(|i| columns.iter().map(|c| c[i].clone()).collect())
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn discrete(n: usize) -> Levels {
        Levels::Discrete(
            (0..n)
                .map(|i| (toml::Value::Integer(i as i64), i.to_string()))
                .collect(),
        )
    }

    #[test]
    fn grid_is_the_full_product_first_slowest() {
        let pts = grid(&[discrete(2), discrete(3)]).unwrap();
        let labels: Vec<String> = pts
            .iter()
            .map(|p| format!("{}{}", p[0].1, p[1].1))
            .collect();
        assert_eq!(labels, ["00", "01", "02", "10", "11", "12"]);
    }

    #[test]
    fn latin_hypercube_has_one_sample_per_stratum_and_is_reproducible() {
        let interval = Levels::Continuous(Interval {
            min: 10.0,
            max: 20.0,
            log: false,
        });
        let logi = Levels::Continuous(Interval {
            min: 1.0,
            max: 100.0,
            log: true,
        });
        let n = 37;
        let a = latin_hypercube(&[interval.clone(), logi.clone()], n, 42).unwrap();
        let b = latin_hypercube(&[interval, logi], n, 42).unwrap();
        assert_eq!(a, b);
        for (dim, (lo, hi, log)) in [(10.0f64, 20.0f64, false), (1.0, 100.0, true)]
            .into_iter()
            .enumerate()
        {
            let mut hit = vec![0; n];
            for p in &a {
                let x = p[dim].0.as_float().unwrap();
                let u = if log {
                    (x.ln() - lo.ln()) / (hi.ln() - lo.ln())
                } else {
                    (x - lo) / (hi - lo)
                };
                assert!((0.0..1.0).contains(&u), "{x}");
                hit[(u * n as f64) as usize] += 1;
            }
            assert!(hit.iter().all(|&h| h == 1), "dim {dim}: {hit:?}");
        }
        let c = latin_hypercube(&[discrete(3)], 6, 1).unwrap();
        let mut counts = [0; 3];
        for p in &c {
            counts[p[0].0.as_integer().unwrap() as usize] += 1;
        }
        assert_eq!(counts, [2, 2, 2]);
        assert_ne!(
            latin_hypercube(&[discrete(5)], 5, 1).unwrap(),
            latin_hypercube(&[discrete(5)], 5, 2).unwrap()
        );
    }

    #[test]
    fn splitmix_matches_its_reference_sequence() {
        // the reference implementation's first outputs (xoshiro.di.unimi.it/splitmix64.c),
        // as published in rand_xoshiro's test
        let mut r = SplitMix64::new(1477776061723855037);
        assert_eq!(r.next_u64(), 1985237415132408290);
        assert_eq!(r.next_u64(), 2979275885539914483);
        assert_eq!(r.next_u64(), 13511426838097143398);
    }
}
