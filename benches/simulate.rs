//! Closed-loop plant throughput for the prototype in each mode: `tracking` simulations/s
//! (the explorer's unit of work) and plant steps/s.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use meha_core::params::Mode;
use meha_core::scenario::{self, run::TRANSIENT_S};
use std::hint::black_box;

fn simulate(c: &mut Criterion) {
    let (spec, sizing) = meha_tests::plant_cases::prototype();
    let mut g = c.benchmark_group("tracking (simulations)");
    g.throughput(Throughput::Elements(1));
    for mode in Mode::ALL {
        g.bench_function(mode.name(), |b| {
            b.iter(|| {
                black_box(scenario::tracking(black_box(&spec), black_box(&sizing), mode).ok())
            });
        });
    }
    g.finish();
    let mut g = c.benchmark_group("tracking (plant steps)");
    for mode in Mode::ALL {
        let m = scenario::tracking(&spec, &sizing, mode).expect("prototype tracks");
        let steps = ((TRANSIENT_S + 1.0 / spec.requirement.frequency_hz) / m.dt_s).round() as u64;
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
