//! Pareto filter throughput (points/s) at 1e5, 1e6 and 1e7 points, 2 and 3 objectives.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

/// Deterministic pseudo-random points with a front of realistic size: an anticorrelated
/// cloud (the two objectives trade off) with noise, coarsely rounded so ties occur.
fn points(n: usize, m: usize) -> Vec<f64> {
    let mut state = 0x9E37_79B9_7F4A_7C15_u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut v = Vec::with_capacity(n * m);
    for _ in 0..n {
        let t = next();
        v.push((t * 1e4).round());
        for _ in 1..m {
            v.push(((1.0 - t) * 0.8 + 0.2 * next()) * 1e4);
        }
    }
    v
}

fn pareto(c: &mut Criterion) {
    let mut g = c.benchmark_group("pareto");
    g.sample_size(10);
    for m in [2usize, 3] {
        for n in [100_000usize, 1_000_000, 10_000_000] {
            let p = points(n, m);
            let dirs = vec![false; m];
            g.throughput(Throughput::Elements(n as u64));
            g.bench_with_input(
                BenchmarkId::new(format!("{m} objectives"), n),
                &p,
                |b, p| {
                    b.iter(|| black_box(meha_explore::pareto::front(p, &dirs)));
                },
            );
        }
    }
    g.finish();
}

criterion_group!(benches, pareto);
criterion_main!(benches);
