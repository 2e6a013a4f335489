//! Issue 16's study of shorter sine runs for the bandwidth searches (docs/MODEL.md,
//! "Transient and warm start"): against the definition's cold run (0.2 s transient, one
//! period), cold runs with shorter transients and warm starts from a run at a nearby
//! frequency, at the searched bandwidths of a spread of designs (`N` of the 80, both
//! modes; `AMP=4` or `AMP=20` for one amplitude), and the lag over later periods. A study:
//! `cargo test --release --test search_transient_study -- --ignored --nocapture`; it
//! asserts its conclusion, that no cheaper start reaches the tolerance a search would need
//! (0.1 % on the gain, 0.05° on the lag) on every point.
use meha_core::params::Mode;
use meha_core::scenario::response::{self, BandwidthJob, SineJob, point_of};
use meha_core::scenario::{resolve_gains, tracking_many};
use std::fmt::Write as _;

#[test]
#[ignore = "a study (≈ 20 s in release): run with --ignored --nocapture"]
fn warm_study() {
    let n: usize = std::env::var("N")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(24);
    let spread: Vec<_> = meha_tests::spread(80)
        .into_iter()
        .step_by(80 / n)
        .filter_map(|s| {
            let z = meha_core::size(&s).ok()?;
            Some((s, z))
        })
        .collect();
    let modes = [Mode::ActiveActive, Mode::ActiveDamped];
    let jobs: Vec<_> = spread
        .iter()
        .flat_map(|(s, z)| modes.map(|m| (s, z, m)))
        .collect();
    let tracked = tracking_many(&jobs);
    let mut bj = Vec::new();
    for (&(spec, sizing, mode), t) in jobs.iter().zip(&tracked) {
        let Ok(t) = t else { continue };
        bj.push(BandwidthJob {
            spec,
            sizing,
            mode,
            gains: resolve_gains(spec, sizing, mode, None).unwrap(),
            tracking: Some(t),
            nonlinear: true,
        });
    }
    let found = response::bandwidths_many(&bj);
    // variants: (label, transient_s or -periods, warm source ratio)
    let trs: Vec<(String, f64, Option<f64>)> = {
        let mut v = vec![];
        for t in [0.0, 0.02, 0.05, 0.1, 0.15] {
            v.push((format!("cold {t} s"), t, None));
        }
        for p in [0.5, 1.0, 2.0] {
            v.push((format!("cold {p} per"), -p, None));
        }
        for r in [1.0, 1.01, 1.03, 1.0 / 1.03] {
            for t in [0.0, 0.01, 0.02, 0.05] {
                v.push((format!("warm from x{r:.3} {t} s"), t, Some(r)));
            }
            for p in [0.25, 0.5] {
                v.push((format!("warm from x{r:.3} {p} per"), -p, Some(r)));
            }
        }
        v
    };
    let mut worst = vec![(0.0f64, 0.0f64, Vec::<f64>::new(), Vec::<f64>::new()); trs.len()];
    let mut noise = (0.0f64, 0.0f64);
    for (j, b) in bj.iter().zip(&found) {
        let Ok(b) = b else { continue };
        let only: f64 = std::env::var("AMP")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(0.0);
        for (amp, r) in [
            (4.0, b.small_signal.unwrap()),
            (j.spec.requirement.amplitude_deg, b.large_signal.unwrap()),
        ] {
            if only > 0.0 && (amp - only).abs() > 1e-9 {
                continue;
            }
            if !(r.bandwidth_hz > 0.8 && r.bandwidth_hz < 99.0) {
                continue;
            }
            for fr in [0.99, 1.0, 1.01] {
                let f = r.bandwidth_hz * fr;
                let base = SineJob {
                    spec: j.spec,
                    sizing: j.sizing,
                    mode: j.mode,
                    gains: j.gains,
                    amplitude_deg: amp,
                    frequency_hz: f,
                    transient_s: 0.2,
                    start: None,
                };
                let Ok((m0, _)) = response::sine_job_scalar(&base) else {
                    continue;
                };
                let p0 = point_of(f, &m0);
                // period-to-period: cold 0.2 s + 1 period transient.
                let two = SineJob {
                    transient_s: 0.2 + 1.0 / f,
                    ..base
                };
                if let Ok((m2, _)) = response::sine_job_scalar(&two) {
                    let p2 = point_of(f, &m2);
                    noise.0 = noise
                        .0
                        .max((p2.amplitude_ratio / p0.amplitude_ratio - 1.0).abs());
                    noise.1 = noise.1.max((p2.phase_lag_deg - p0.phase_lag_deg).abs());
                }
                let mut jobsv = Vec::new();
                for (_, t, warm) in &trs {
                    let tt = if *t < 0.0 { -t / f } else { *t };
                    let start = match warm.map(|ratio| {
                        let src = SineJob {
                            frequency_hz: f * ratio,
                            ..base
                        };
                        response::sine_job_scalar(&src).map(|x| x.1)
                    }) {
                        Some(Ok(e)) => Some(e),
                        Some(Err(_)) | None => None,
                    };
                    if warm.is_some() && start.is_none() {
                        jobsv.push(SineJob {
                            transient_s: 0.2,
                            ..base
                        });
                        continue;
                    }
                    jobsv.push(SineJob {
                        transient_s: tt,
                        start,
                        ..base
                    });
                }
                let res = response::sine_jobs(&jobsv);
                for (k, r) in res.iter().enumerate() {
                    let Ok((m, _)) = r else { continue };
                    let p = point_of(f, m);
                    let dg = (p.amplitude_ratio / p0.amplitude_ratio - 1.0).abs();
                    let dl = (p.phase_lag_deg - p0.phase_lag_deg).abs();
                    worst[k].0 = worst[k].0.max(dg);
                    worst[k].1 = worst[k].1.max(dl);
                    worst[k].2.push(dg);
                    worst[k].3.push(dl);
                }
            }
        }
    }
    eprintln!(
        "period-to-period (cold 0.2 s vs 0.2 s + 1 period): gain {:.4} %, lag {:.4}°",
        100.0 * noise.0,
        noise.1
    );
    for (k, (l, _, _)) in trs.iter().enumerate() {
        let w = &mut worst[k];
        w.2.sort_by(f64::total_cmp);
        w.3.sort_by(f64::total_cmp);
        let p = |v: &Vec<f64>, q: f64| {
            v.get(((v.len() as f64 - 1.0) * q) as usize)
                .copied()
                .unwrap_or(0.0)
        };
        eprintln!(
            "{l:28} gain max {:.4} % p90 {:.4} %  lag max {:.4}° p90 {:.4}°  (n {})",
            100.0 * w.0,
            100.0 * p(&w.2, 0.9),
            w.1,
            p(&w.3, 0.9),
            w.2.len()
        );
        // The conclusion: none within 0.1 % / 0.05° on every point.
        assert!(
            w.2.is_empty() || w.0 > 1e-3 || w.1 > 0.05,
            "{l} reaches the tolerance"
        );
    }
}

#[test]
#[ignore = "a study (≈ 10 s in release): run with --ignored --nocapture"]
fn periods_study() {
    let n: usize = std::env::var("N")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(16);
    let spread: Vec<_> = meha_tests::spread(80)
        .into_iter()
        .step_by(80 / n)
        .filter_map(|s| {
            let z = meha_core::size(&s).ok()?;
            Some((s, z))
        })
        .collect();
    let modes = [Mode::ActiveActive, Mode::ActiveDamped];
    let jobs: Vec<_> = spread
        .iter()
        .flat_map(|(s, z)| modes.map(|m| (s, z, m)))
        .collect();
    let tracked = tracking_many(&jobs);
    let mut bj = Vec::new();
    for (&(spec, sizing, mode), t) in jobs.iter().zip(&tracked) {
        let Ok(t) = t else { continue };
        bj.push(BandwidthJob {
            spec,
            sizing,
            mode,
            gains: resolve_gains(spec, sizing, mode, None).unwrap(),
            tracking: Some(t),
            nonlinear: true,
        });
    }
    let found = response::bandwidths_many(&bj);
    for (j, b) in bj.iter().zip(&found) {
        let Ok(b) = b else { continue };
        for (amp, r) in [
            (4.0, b.small_signal.unwrap()),
            (20.0, b.large_signal.unwrap()),
        ] {
            if !(r.bandwidth_hz > 0.8 && r.bandwidth_hz < 99.0) {
                continue;
            }
            let f = r.bandwidth_hz;
            let mut line = format!(
                "{} {} {} {} {:?} ±{amp} f {f:.3}:",
                j.spec.design.lever_mm,
                j.spec.design.lead_mm,
                j.spec.design.gear_ratio,
                j.spec.design.output_piston_mm,
                j.mode
            );
            let v: Vec<SineJob> = (0..8)
                .map(|k| SineJob {
                    spec: j.spec,
                    sizing: j.sizing,
                    mode: j.mode,
                    gains: j.gains,
                    amplitude_deg: amp,
                    frequency_hz: f,
                    transient_s: 0.2 + f64::from(k) / f,
                    start: None,
                })
                .collect();
            for (m, _) in response::sine_jobs(&v).into_iter().flatten() {
                let p = point_of(f, &m);
                write!(line, " {:.4}/{:.2}", p.amplitude_ratio, p.phase_lag_deg)
                    .expect("a String takes any write");
            }
            eprintln!("{line}");
        }
    }
}
