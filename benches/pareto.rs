//! Pareto filter throughput (points/s) at 1e5, 1e6 and 1e7 points, 2 and 3 objectives, beside
//! the naive O(n²) definition at 1e4 points (and the fast front at 1e4 for the ratio).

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

/// The naive O(n²) front (every point against every other), all objectives minimised: the
/// baseline the exact sweeps are measured beside.
fn naive_front(p: &[f64], m: usize) -> Vec<usize> {
    let n = p.len() / m;
    let row = |i: usize| &p[i * m..(i + 1) * m];
    (0..n)
        .filter(|&i| {
            !(0..n).any(|j| {
                let (a, b) = (row(j), row(i));
                a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y)
            })
        })
        .collect()
}

fn pareto(c: &mut Criterion) {
    let mut g = c.benchmark_group("pareto");
    g.sample_size(10);
    for m in [2usize, 3] {
        let n = 10_000;
        let p = points(n, m);
        let dirs = vec![false; m];
        assert_eq!(
            naive_front(&p, m),
            meha_explore::pareto::front(&p, &dirs),
            "the sweep and the definition agree"
        );
        g.throughput(Throughput::Elements(n as u64));
        g.bench_with_input(
            BenchmarkId::new(format!("{m} objectives (baseline: naive O(n^2))"), n),
            &p,
            |b, p| b.iter(|| black_box(naive_front(p, m))),
        );
    }
    for m in [2usize, 3] {
        for n in [10_000usize, 100_000, 1_000_000, 10_000_000] {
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
