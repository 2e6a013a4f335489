//! Sizing + feasibility throughput (designs/s), validated path vs the unchecked hot path.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

fn sizing(c: &mut Criterion) {
    let designs = meha_tests::spread(1000);
    let mut g = c.benchmark_group("sizing");
    g.throughput(Throughput::Elements(designs.len() as u64));
    g.bench_function("size (validated)", |b| {
        b.iter(|| {
            for s in &designs {
                black_box(meha_core::size(black_box(s)).ok());
            }
        });
    });
    g.bench_function("size_unchecked", |b| {
        b.iter(|| {
            for s in &designs {
                black_box(meha_core::sizing::size_unchecked(black_box(s)));
            }
        });
    });
    g.finish();
}

criterion_group!(benches, sizing);
criterion_main!(benches);
