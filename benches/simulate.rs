//! Closed-loop plant throughput: `tracking` simulations/s (the explorer's unit of work) for
//! the prototype in each mode and for a spread of designs, beside the baseline of before
//! issue 6 (the window's default step for the whole run, `tracking_fixed_step`), and plant
//! steps/s; the spread also through `tracking_many` (four designs in lockstep lanes).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use meha_core::params::Mode;
use meha_core::scenario::{self, run::TRANSIENT_S};
use std::hint::black_box;

const PAIR: [Mode; 2] = [Mode::ActiveActive, Mode::ActiveDamped];

fn simulate(c: &mut Criterion) {
    let (spec, sizing) = meha_tests::plant_cases::prototype();
    let mut g = c.benchmark_group("simulate");
    g.throughput(Throughput::Elements(1));
    for mode in Mode::ALL {
        g.bench_function(format!("prototype {}", mode.name()), |b| {
            b.iter(|| {
                black_box(scenario::tracking(black_box(&spec), black_box(&sizing), mode).ok())
            });
        });
        g.bench_function(
            format!("prototype {} (baseline: fixed step)", mode.name()),
            |b| {
                b.iter(|| {
                    black_box(
                        scenario::tracking_fixed_step(black_box(&spec), black_box(&sizing), mode)
                            .ok(),
                    )
                });
            },
        );
    }
    // The spread: designs of `meha_tests::spread` that track in both modes.
    let spread: Vec<_> = meha_tests::spread(80)
        .into_iter()
        .filter_map(|s| {
            let z = meha_core::size(&s).ok()?;
            let ok = PAIR.iter().all(|&m| scenario::tracking(&s, &z, m).is_ok());
            ok.then_some((s, z))
        })
        .collect();
    g.throughput(Throughput::Elements(2 * spread.len() as u64));
    g.bench_function(
        format!("spread of {} designs x 2 modes", spread.len()),
        |b| {
            b.iter(|| {
                for (s, z) in &spread {
                    for m in PAIR {
                        black_box(scenario::tracking(s, z, m).ok());
                    }
                }
            });
        },
    );
    let jobs: Vec<_> = spread
        .iter()
        .flat_map(|(s, z)| PAIR.map(|m| (s, z, m)))
        .collect();
    g.bench_function(
        format!("spread of {} designs x 2 modes (lanes, auto)", spread.len()),
        |b| {
            b.iter(|| black_box(scenario::tracking_many(black_box(&jobs))));
        },
    );
    g.bench_function(
        format!(
            "spread of {} designs x 2 modes (lanes of 4, AVX2)",
            spread.len()
        ),
        |b| {
            b.iter(|| {
                black_box(scenario::tracking_many_with(
                    black_box(&jobs),
                    scenario::LaneKernel::Avx2,
                ))
            });
        },
    );
    g.bench_function(
        format!(
            "spread of {} designs x 2 modes (lanes of 4, portable)",
            spread.len()
        ),
        |b| {
            b.iter(|| {
                black_box(scenario::tracking_many_with(
                    black_box(&jobs),
                    scenario::LaneKernel::Portable,
                ))
            });
        },
    );
    g.bench_function(
        format!("spread of {} designs x 2 modes (baseline)", spread.len()),
        |b| {
            b.iter(|| {
                for (s, z) in &spread {
                    for m in PAIR {
                        black_box(scenario::tracking_fixed_step(s, z, m).ok());
                    }
                }
            });
        },
    );
    g.finish();
    let mut g = c.benchmark_group("simulate (plant steps)");
    for mode in Mode::ALL {
        let m = scenario::tracking(&spec, &sizing, mode).expect("prototype tracks");
        let period = 1.0 / spec.requirement.frequency_hz;
        let dt_tr =
            TRANSIENT_S / (TRANSIENT_S / (scenario::run::TRANSIENT_DT_FACTOR * m.dt_s)).ceil();
        let steps = (TRANSIENT_S / dt_tr + period / m.dt_s).round() as u64;
        g.throughput(Throughput::Elements(steps));
        g.bench_function(mode.name(), |b| {
            b.iter(|| {
                black_box(scenario::tracking(black_box(&spec), black_box(&sizing), mode).ok())
            });
        });
    }
    g.finish();
}

criterion_group!(benches, simulate);
criterion_main!(benches);
