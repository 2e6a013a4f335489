//! Cost of the bandwidth outputs (issues 11, 16) per design and mode, on the spread of
//! designs that track in both modes: the `auto` gain rule, the linear bandwidth (linearise +
//! scan), and the two nonlinear searches (`add_bandwidths` after the tracking runs, as the
//! explorer calls it). Prints once the sine runs (and of them the scouts) and plant steps per
//! search; with `MEHA_BENCH_DUMP=<file>` writes the three bandwidths of every (design, mode),
//! one line each, to compare two versions of the search.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use meha_core::params::Mode;
use meha_core::scenario::{self, response};
use std::fmt::Write as _;
use std::hint::black_box;

const PAIR: [Mode; 2] = [Mode::ActiveActive, Mode::ActiveDamped];

fn bandwidths(c: &mut Criterion) {
    let spread: Vec<_> = meha_tests::spread(80)
        .into_iter()
        .filter_map(|s| {
            let z = meha_core::size(&s).ok()?;
            let ok = PAIR.iter().all(|&m| scenario::tracking(&s, &z, m).is_ok());
            ok.then_some((s, z))
        })
        .collect();
    let jobs: Vec<_> = spread
        .iter()
        .flat_map(|(s, z)| PAIR.map(|m| (s, z, m)))
        .collect();
    let gains: Vec<_> = jobs
        .iter()
        .map(|&(s, z, m)| scenario::resolve_gains(s, z, m, None).expect("auto gains"))
        .collect();
    let tracked = scenario::tracking_many(&jobs);
    // The searches' statistics, once.
    let bj: Vec<response::BandwidthJob<'_>> = jobs
        .iter()
        .zip(&gains)
        .zip(&tracked)
        .map(
            |((&(spec, sizing, mode), &gains), t)| response::BandwidthJob {
                spec,
                sizing,
                mode,
                gains,
                tracking: t.as_ref().ok(),
                nonlinear: true,
            },
        )
        .collect();
    let found = response::bandwidths_many(&bj);
    let (mut small, mut large, mut n) = (0, 0, 0);
    let (mut small_steps, mut large_steps) = (0, 0);
    let (mut small_scouts, mut large_scouts) = (0, 0);
    let mut dump = String::new();
    for b in found.iter().flatten() {
        if let (Some(s), Some(l)) = (b.small_signal, b.large_signal) {
            small += s.runs;
            large += l.runs;
            small_steps += s.steps;
            large_steps += l.steps;
            small_scouts += s.scouts;
            large_scouts += l.scouts;
            n += 1;
            writeln!(
                dump,
                "{} {} {}",
                b.linear.bandwidth_hz, s.bandwidth_hz, l.bandwidth_hz
            )
            .expect("a String takes any write");
        }
    }
    if let Some(path) = std::env::var_os("MEHA_BENCH_DUMP") {
        std::fs::write(path, dump).expect("dump written");
    }
    eprintln!(
        "{n} searched (design, mode): sine runs per search {:.2} small signal, {:.2} large \
         signal (of them scouts {:.2}, {:.2}); plant steps per search {:.0} small signal, \
         {:.0} large signal",
        small as f64 / f64::from(n.max(1)),
        large as f64 / f64::from(n.max(1)),
        small_scouts as f64 / f64::from(n.max(1)),
        large_scouts as f64 / f64::from(n.max(1)),
        small_steps as f64 / f64::from(n.max(1)),
        large_steps as f64 / f64::from(n.max(1)),
    );

    let mut g = c.benchmark_group("response");
    g.throughput(Throughput::Elements(jobs.len() as u64));
    g.bench_function(
        format!("auto gain rule, {} designs x 2 modes", spread.len()),
        |b| {
            b.iter(|| {
                for &(s, z, m) in &jobs {
                    black_box(scenario::resolve_gains(s, z, m, None).ok());
                }
            });
        },
    );
    g.bench_function(
        format!("linear bandwidth, {} designs x 2 modes", spread.len()),
        |b| {
            b.iter(|| {
                for (&(s, z, m), &k) in jobs.iter().zip(&gains) {
                    let lin = response::linear_model(s, z, m, k).expect("linear model");
                    black_box(response::linear_bandwidth(&lin.closed_loop()));
                }
            });
        },
    );
    g.sample_size(10);
    g.bench_function(
        format!("nonlinear searches, {} designs x 2 modes", spread.len()),
        |b| {
            b.iter(|| {
                let mut r = tracked.clone();
                response::add_bandwidths(&jobs, &mut r, true);
                black_box(r)
            });
        },
    );
    g.finish();
}

criterion_group!(benches, bandwidths);
criterion_main!(benches);
