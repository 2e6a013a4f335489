//! The preparation of every simulation, for instruction counts (issue 16): for each of the
//! benches' 80-design spread ([`meha_tests::spread`]) × 2 modes, the `auto` gain rule with its
//! shared deflection loop (`resolve_gains_sharing`), the step limit as a ±20° tracking run
//! prepares it (`Plant::new` + `stability::step_limit`) and the linear bandwidth from the
//! rule's loop — each part in an `#[inline(never)]` function, so that callgrind's inclusive
//! counts ÷ 160 give the instructions per design and mode:
//!
//! ```text
//! CARGO_PROFILE_RELEASE_DEBUG=1 cargo build --release -p meha-tests --example preparation
//! valgrind --tool=callgrind --callgrind-out-file=cg target/release/examples/preparation
//! callgrind_annotate --tree=calling --inclusive=yes cg | grep -E '> .*prep_(gains|limit|bw)'
//! ```
//!
//! `preparation N` repeats the whole N times; `DUMP=1 preparation` prints every gain, step
//! limit and bandwidth (`{:?}`, round-trip exact) to compare two builds bit for bit.
#![allow(clippy::print_stdout, clippy::unwrap_used)]

use meha_core::params::Mode;
use meha_core::plant::linear::DeflectionLoop;
use meha_core::plant::{Gains, Partner, Plant, stability};
use meha_core::scenario::{self, response};
use meha_core::{Sizing, Spec};
use meha_tests::spread;
use std::hint::black_box;

type Job<'a> = (&'a Spec, &'a Sizing, Mode);

/// Lever range of a ±20° tracking run's plant (`scenario::run`: 1.5 × span + 0.1 rad).
fn tracking_range() -> f64 {
    (1.5 * 20f64.to_radians() + 0.1).min(1.4)
}

#[inline(never)]
fn prep_gains(jobs: &[Job]) -> Vec<(Gains, Option<DeflectionLoop>)> {
    jobs.iter()
        .map(|&(s, z, m)| scenario::run::resolve_gains_sharing(s, z, m, None).unwrap())
        .collect()
}

#[inline(never)]
fn prep_limit(jobs: &[Job], gains: &[Gains]) -> f64 {
    let mut acc = 0.0;
    for (&(s, z, m), &g) in jobs.iter().zip(gains) {
        let p = Plant::new(s, z, g, scenario::run::DT_MAX, tracking_range()).unwrap();
        acc += stability::step_limit(&p, Partner::of(m)).0;
    }
    acc
}

#[inline(never)]
fn prep_bw(shared: &[(Gains, Option<DeflectionLoop>)]) -> f64 {
    let mut acc = 0.0;
    for (_, l) in shared {
        acc += response::linear_bandwidth(l.as_ref().unwrap()).bandwidth_hz;
    }
    acc
}

fn main() {
    let sized: Vec<(Spec, Sizing)> = spread(80)
        .into_iter()
        .filter_map(|s| {
            let z = meha_core::size(&s).ok()?;
            Some((s, z))
        })
        .collect();
    let pair = [Mode::ActiveActive, Mode::ActiveDamped];
    let jobs: Vec<Job> = sized
        .iter()
        .flat_map(|(s, z)| pair.map(|m| (s, z, m)))
        .collect();
    let reps: usize = std::env::args().nth(1).map_or(1, |a| a.parse().unwrap());
    let mut acc = 0.0;
    let mut shared = Vec::new();
    for _ in 0..reps {
        shared = prep_gains(&jobs);
        let gains: Vec<Gains> = shared.iter().map(|x| x.0).collect();
        acc += prep_limit(&jobs, &gains);
        acc += prep_bw(&shared);
    }
    black_box(acc);
    if std::env::var_os("DUMP").is_some() {
        for (&(s, z, m), (g, l)) in jobs.iter().zip(&shared) {
            let p = Plant::new(s, z, *g, scenario::run::DT_MAX, tracking_range()).unwrap();
            let limit = stability::step_limit(&p, Partner::of(m));
            let b = response::linear_bandwidth(l.as_ref().unwrap());
            println!(
                "{} {} {} {} {m:?} {:?} {:?} {:?} {limit:?} {b:?}",
                s.design.lead_mm,
                s.design.gear_ratio,
                s.design.output_piston_mm,
                s.design.lever_mm,
                g.kp_position,
                g.kp_speed,
                g.ki_speed
            );
        }
    }
    eprintln!("{} design-modes", jobs.len());
}
