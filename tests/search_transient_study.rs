//! Issue 16's study of shorter sine runs for the bandwidth searches (docs/MODEL.md,
//! "Transient and warm start"): against the definition's cold run (0.2 s transient, one
//! period), cold runs with shorter transients and warm starts from a run at a nearby
//! frequency, at the searched bandwidths of a spread of designs (`N` of the 80, both
//! modes; `AMP=4` or `AMP=20` for one amplitude), and the lag over later periods. A study:
//! `cargo test --release --test search_transient_study -- --ignored --nocapture`; it
//! asserts its conclusion, that no cheaper start reaches the tolerance a search would need
//! (0.1 % on the gain, 0.05° on the lag) on every point. And the study of the searches'
//! own steps (`step_study`, docs/MODEL.md "Step of the search runs"; `WIN`, `TR`: lists of
//! candidate window and transient steps, `SAFETY_W`, `SAFETY_T`: their stability fractions,
//! `SPREAD_EVERY`: compare every n-th spread job with the dt/10 searches too).
use meha_core::params::{Mode, Spec};
use meha_core::scenario::response::{self, BandwidthJob, SineJob, SineSteps, point_of};
use meha_core::scenario::{resolve_gains, tracking_many};
use meha_core::sizing::Sizing;
use meha_tests::plant_cases::{self, EXTREMES};
use std::fmt::Write as _;

/// Every `every`-th design of the bench's spread (`meha_tests::spread(80)`) that can be sized.
fn sized_spread(every: usize) -> Vec<(Spec, Sizing)> {
    meha_tests::spread(80)
        .into_iter()
        .step_by(every)
        .filter_map(|s| {
            let z = meha_core::size(&s).ok()?;
            Some((s, z))
        })
        .collect()
}

/// The spread's designs in the two modes the bench searches.
fn in_spread_modes(spread: &[(Spec, Sizing)]) -> Vec<(&Spec, &Sizing, Mode)> {
    let modes = [Mode::ActiveActive, Mode::ActiveDamped];
    spread
        .iter()
        .flat_map(|(s, z)| modes.map(|m| (s, z, m)))
        .collect()
}

/// The study's setting `k` from the environment, else `d`.
fn env_or<T: std::str::FromStr>(k: &str, d: T) -> T {
    std::env::var(k)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(d)
}

/// The study's list `k` ("a,b,c") from the environment, else `d`.
fn env_list(k: &str, d: &[f64]) -> Vec<f64> {
    std::env::var(k)
        .ok()
        .map(|s| s.split(',').map(|x| x.parse().unwrap()).collect())
        .unwrap_or(d.to_vec())
}

#[test]
#[ignore = "a study (≈ 20 s in release): run with --ignored --nocapture"]
fn warm_study() {
    let n: usize = env_or("N", 24);
    let spread = sized_spread(80 / n);
    let jobs = in_spread_modes(&spread);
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
                    steps: None,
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
    let n: usize = env_or("N", 16);
    let spread = sized_spread(80 / n);
    let jobs = in_spread_modes(&spread);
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
                    steps: None,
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

/// The convergence study's designs (the prototype and `EXTREMES`), each with its auto gains
/// and tracking run, in every mode.
fn step_study_jobs() -> Vec<(String, meha_core::Spec, meha_core::Sizing, Mode)> {
    let mut cases = vec![("prototype".to_string(), plant_cases::prototype())];
    for (name, kv) in EXTREMES {
        cases.push((name.to_string(), plant_cases::with_design(kv)));
    }
    let mut out = Vec::new();
    for (name, (s, z)) in cases {
        for mode in Mode::ALL {
            out.push((name.clone(), s.clone(), z.clone(), mode));
        }
    }
    out
}

/// A variant of the step study.
#[derive(Debug, Clone, Copy)]
enum Variant {
    /// The adopted default, `response::search_steps` of each amplitude.
    Adopted,
    /// Every run at these steps (`None`: the tracking run's default step).
    At(Option<SineSteps>),
}

impl Variant {
    fn steps(self, amplitude_deg: f64) -> Option<SineSteps> {
        match self {
            Variant::Adopted => response::search_steps(amplitude_deg),
            Variant::At(s) => s,
        }
    }
}

/// The label of a variant of the study.
fn steps_label(v: Variant) -> String {
    let Variant::At(s) = v else {
        return "search_steps (the default)".into();
    };
    s.map_or("tracking default".into(), |s| {
        format!(
            "win {:.3e} ({:.3}×lim) tr {:.3e} ({:.3}×lim)",
            s.window_s, s.window_safety, s.transient_s, s.transient_safety
        )
    })
}

/// Issue 16's step study of the search runs (docs/MODEL.md, "Step of the search runs"):
/// every nonlinear bandwidth of the convergence study's 9 designs × 3 modes searched with
/// the sine runs at candidate steps, against the same search at a tenth of the default step
/// throughout (the dt → 0 limit, itself checked against a twentieth); and the amplitude
/// ratio and lag of single runs at the reference bandwidths; and the plant steps per search
/// on the bench's spread (80 designs × 2 modes). `cargo test --release --test
/// search_transient_study step_study -- --ignored --nocapture`.
#[test]
#[ignore = "a study (≈ 1 min in release): run with --ignored --nocapture"]
fn step_study() {
    let with =
        |jobs: &[BandwidthJob<'_>], v: Variant| response::bandwidths_many_at(jobs, |a| v.steps(a));
    let cases = step_study_jobs();
    let tracked: Vec<_> = cases
        .iter()
        .map(|(_, s, z, m)| meha_core::scenario::tracking(s, z, *m).unwrap())
        .collect();
    let jobs: Vec<BandwidthJob<'_>> = cases
        .iter()
        .zip(&tracked)
        .map(|((_, spec, sizing, mode), t)| BandwidthJob {
            spec,
            sizing,
            mode: *mode,
            gains: resolve_gains(spec, sizing, *mode, None).unwrap(),
            tracking: Some(t),
            nonlinear: true,
        })
        .collect();
    for (j, (name, ..)) in jobs.iter().zip(&cases) {
        let limit = meha_core::plant::stability::step_limit(
            &meha_core::plant::Plant::new(j.spec, j.sizing, j.gains, 6.67e-5, 0.5).unwrap(),
            meha_core::plant::Partner::of(j.mode),
        )
        .0;
        eprintln!(
            "{name:24} {:13} stability limit {limit:.3e} s",
            j.mode.name()
        );
    }
    let today = SineSteps {
        window_s: meha_core::scenario::run::DT_MAX,
        window_safety: meha_core::scenario::run::DT_SAFETY,
        transient_s: 1e-4,
        transient_safety: 0.15,
    };
    // The dt → 0 limit: a tenth of the default step throughout (window and transient), as
    // the tracking runs' study; checked against a twentieth.
    let tenth = SineSteps {
        window_s: today.window_s,
        window_safety: today.window_safety,
        transient_s: today.window_s,
        transient_safety: today.window_safety,
    }
    .scaled(0.1);
    let fine: Vec<_> = jobs
        .iter()
        .map(|j| BandwidthJob {
            tracking: None,
            ..*j
        })
        .collect();
    let reference = response::bandwidths_many_at(&fine, |_| Some(tenth));
    let finer = response::bandwidths_many_at(&fine, |_| Some(tenth.scaled(0.5)));
    let bw = |b: &Result<response::Bandwidths, _>| {
        let b = b.as_ref().unwrap();
        [
            b.small_signal.unwrap().bandwidth_hz,
            b.large_signal.unwrap().bandwidth_hz,
        ]
    };
    let compare = |label: &str, got: &[Result<response::Bandwidths, meha_core::SimError>]| {
        let mut worst = [(0.0f64, String::new()), (0.0f64, String::new())];
        for ((r, g), (name, _, _, mode)) in reference.iter().zip(got).zip(&cases) {
            let (r, g) = (bw(r), bw(g));
            for k in 0..2 {
                let d = (g[k] / r[k] - 1.0).abs();
                if d > worst[k].0 {
                    worst[k] = (d, format!("{name}, {}", mode.name()));
                }
            }
        }
        eprintln!(
            "{label:60} ±4°: {:.3} % ({}) ±20°: {:.3} % ({})",
            100.0 * worst[0].0,
            worst[0].1,
            100.0 * worst[1].0,
            worst[1].1
        );
        worst[0].0.max(worst[1].0)
    };
    compare("reference dt/20 against dt/10", &finer);
    // The conclusion: the searches' own steps keep every bandwidth within the 0.5 %.
    let adopted = response::bandwidths_many(&jobs);
    assert!(compare("search_steps (the default)", &adopted) < 5e-3);
    let mut variants = vec![Variant::Adopted, Variant::At(None)];
    let w_list = env_list("WIN", &[6.67e-5, 1e-4, 1.33e-4]);
    let t_list = env_list("TR", &[1e-4, 1.5e-4, 2e-4]);
    let (safety_w, safety_t) = (env_or("SAFETY_W", 0.1), env_or("SAFETY_T", 0.15));
    for &w in &w_list {
        for &t in &t_list {
            variants.push(Variant::At(Some(SineSteps {
                window_s: w,
                window_safety: safety_w,
                transient_s: t,
                transient_safety: safety_t,
            })));
        }
    }
    for v in &variants {
        let got = with(&jobs, *v);
        compare(&steps_label(*v), &got);
        // Single runs at the reference bandwidths (fixed frequencies).
        let mut sj = Vec::new();
        let mut rj = Vec::new();
        for (j, r) in jobs.iter().zip(&reference) {
            let r = bw(r);
            for (amp, f) in [(4.0, r[0]), (j.spec.requirement.amplitude_deg, r[1])] {
                let job = SineJob {
                    spec: j.spec,
                    sizing: j.sizing,
                    mode: j.mode,
                    gains: j.gains,
                    amplitude_deg: amp,
                    frequency_hz: f,
                    transient_s: 0.2,
                    start: None,
                    steps: v.steps(amp),
                };
                sj.push(job);
                rj.push(SineJob {
                    steps: Some(tenth),
                    ..job
                });
            }
        }
        let (a, b) = (response::sine_jobs(&sj), response::sine_jobs(&rj));
        let (mut dg, mut dl) = ([0.0f64; 2], [0.0f64; 2]);
        for (k, (x, y)) in a.iter().zip(&b).enumerate() {
            let (p, q) = (
                point_of(sj[k].frequency_hz, &x.as_ref().unwrap().0),
                point_of(sj[k].frequency_hz, &y.as_ref().unwrap().0),
            );
            dg[k % 2] = dg[k % 2].max((p.amplitude_ratio / q.amplitude_ratio - 1.0).abs());
            dl[k % 2] = dl[k % 2].max((p.phase_lag_deg - q.phase_lag_deg).abs());
        }
        eprintln!(
            "{:60}   at the reference bandwidth: ±4° gain {:.3} % lag {:.3}°, ±20° gain {:.3} % lag {:.3}°",
            "",
            100.0 * dg[0],
            dl[0],
            100.0 * dg[1],
            dl[1]
        );
    }
    // Cost on the bench's spread.
    let spread = sized_spread(1);
    let sj = in_spread_modes(&spread);
    let st = tracking_many(&sj);
    let sjobs: Vec<BandwidthJob<'_>> = sj
        .iter()
        .zip(&st)
        .filter_map(|(&(spec, sizing, mode), t)| {
            Some(BandwidthJob {
                spec,
                sizing,
                mode,
                gains: resolve_gains(spec, sizing, mode, None).ok()?,
                tracking: Some(t.as_ref().ok()?),
                nonlinear: true,
            })
        })
        .collect();
    let every: usize = env_or("SPREAD_EVERY", 0.0) as usize;
    if every > 0 {
        let sub: Vec<BandwidthJob<'_>> = sjobs.iter().step_by(every).copied().collect();
        let fine: Vec<_> = sub
            .iter()
            .map(|j| BandwidthJob {
                tracking: None,
                ..*j
            })
            .collect();
        let r = response::bandwidths_many_at(&fine, |_| Some(tenth));
        for v in &variants {
            let got = with(&sub, *v);
            let mut d: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
            for ((a, b), sj) in got.iter().zip(&r).zip(&sub) {
                let (Ok(a), Ok(b)) = (a, b) else { continue };
                for (k, (x, y)) in [
                    (a.small_signal.unwrap(), b.small_signal.unwrap()),
                    (a.large_signal.unwrap(), b.large_signal.unwrap()),
                ]
                .into_iter()
                .enumerate()
                {
                    if y.bandwidth_hz > 0.0 {
                        let e = (x.bandwidth_hz / y.bandwidth_hz - 1.0).abs();
                        // Another crossing (the search assumes one): not a step effect.
                        if e > 0.05 {
                            eprintln!(
                                "  other crossing at {}°: lead {} gear {} piston {} {:?}: {x:?} vs {y:?}",
                                [4, 20][k],
                                sj.spec.design.lead_mm,
                                sj.spec.design.gear_ratio,
                                sj.spec.design.output_piston_mm,
                                sj.mode
                            );
                            continue;
                        }
                        if e > 0.005 {
                            eprintln!(
                                "  over 0.5 % at {}°: lead {} gear {} piston {} {:?}: {x:?} vs {y:?}",
                                [4, 20][k],
                                sj.spec.design.lead_mm,
                                sj.spec.design.gear_ratio,
                                sj.spec.design.output_piston_mm,
                                sj.mode
                            );
                        }
                        d[k].push(e);
                    }
                }
            }
            for x in &mut d {
                x.sort_by(f64::total_cmp);
            }
            let q = |x: &Vec<f64>, p: f64| 100.0 * x[((x.len() - 1) as f64 * p) as usize];
            eprintln!(
                "spread/{every} vs dt/10 {:54} ±4° median {:.3} p90 {:.3} max {:.3} %, ±20° median {:.3} p90 {:.3} max {:.3} % ({} searches)",
                steps_label(*v),
                q(&d[0], 0.5),
                q(&d[0], 0.9),
                q(&d[0], 1.0),
                q(&d[1], 0.5),
                q(&d[1], 0.9),
                q(&d[1], 1.0),
                d[0].len()
            );
        }
    }
    for v in &variants {
        let t0 = std::time::Instant::now();
        let got = with(&sjobs, *v);
        let el = t0.elapsed().as_secs_f64();
        let (mut runs, mut steps, mut n) = ([0usize; 2], [0usize; 2], 0usize);
        for b in got.iter().flatten() {
            let (s, l) = (b.small_signal.unwrap(), b.large_signal.unwrap());
            runs[0] += s.runs;
            runs[1] += l.runs;
            steps[0] += s.steps;
            steps[1] += l.steps;
            n += 1;
        }
        let n = n as f64;
        eprintln!(
            "spread {:60} ±4°: {:.2} runs {:.0} steps, ±20°: {:.2} runs {:.0} steps; {el:.2} s",
            steps_label(*v),
            runs[0] as f64 / n,
            steps[0] as f64 / n,
            runs[1] as f64 / n,
            steps[1] as f64 / n,
        );
    }
}

/// Every `every`-th design of `examples/quick.toml`'s grid (the prototype with its six design
/// axes) with a lead of at least `lead_min` mm that sizes and is feasible (the explorer's
/// `ok` rows are simulated, the infeasible ones not).
fn quick_designs(every: usize, lead_min: f64) -> Vec<(Spec, Sizing)> {
    meha_tests::quick_grid(every, |[lead, ..]| lead >= lead_min - 1e-9)
}

/// Issue 16's check of a coarser ±4° step on `examples/quick.toml` (docs/MODEL.md, "Step of
/// the search runs"): the ±4° searches of every `QUICK_EVERY`-th (default 23) feasible
/// design of the quick grid with a lead ≥ `LEAD_MIN` mm (default 2: the lead-2…3 mm
/// active-active designs at 13–14 Hz that a coarser step moved by up to 0.77 % with the held
/// controller) in the two modes, at candidate steps (`WIN`, `TR`) against the same search at
/// 1e-5 s throughout (the step study's dt/10); per candidate the median, p99 and max change
/// and the plant steps per search. The ±20° searches are not run (they do not feed the ±4°
/// ones). Asserts that the adopted step keeps every ±4° bandwidth within 0.5 %, or within 1 %
/// with its final bracket overlapping the reference's (the bracket class, docs/MODEL.md).
/// `cargo test --release --test search_transient_study quick_small_signal_step_study --
/// --ignored --nocapture` (≈ 2 min in release on 2 cores).
#[test]
#[ignore = "a study (≈ 2 min in release): run with --ignored --nocapture"]
fn quick_small_signal_step_study() {
    use response::{SMALL_SIGNAL_AMPLITUDE_DEG, SearchJob};
    // `DESIGNS`: explicit designs instead, "lead,gear,input,output,shaft,lever;…" (e.g. the
    // ones a candidate moved most in a full run of the grid).
    let designs = match std::env::var("DESIGNS") {
        Ok(list) => meha_tests::designs_listed(&list),
        Err(_) => quick_designs(
            env_or("QUICK_EVERY", 23.0) as usize,
            env_or("LEAD_MIN", 2.0),
        ),
    };
    let jobs = in_spread_modes(&designs);
    // `AMP=20`: the ±20° searches instead (from the guess min(0.95 × linear,
    // 1.3 × saturation), without the tracking point: the steps' effect alone).
    let large = env_or("AMP", SMALL_SIGNAL_AMPLITUDE_DEG) > 10.0;
    let amplitude = if large {
        20.0
    } else {
        SMALL_SIGNAL_AMPLITUDE_DEG
    };
    // The ±4° search job as `bandwidths_many` builds it (guess: the smaller of 0.95 × the
    // linear bandwidth and 1.15 × the ±4° saturation frequency).
    let mut base: Vec<SearchJob<'_>> = Vec::new();
    for &(spec, sizing, mode) in &jobs {
        let Ok(gains) = resolve_gains(spec, sizing, mode, None) else {
            continue;
        };
        let Ok(lin) = response::linear_loop(spec, sizing, mode, gains) else {
            continue;
        };
        let linear = response::linear_bandwidth(&lin).bandwidth_hz;
        let sat = response::saturation_hz(spec, sizing, mode, amplitude).unwrap();
        let lin_guess = response::LINEAR_GUESS * linear;
        let per_sat = if large {
            response::LARGE_GUESS
        } else {
            response::SMALL_GUESS
        };
        let guess = if sat > 0.0 {
            lin_guess.min(per_sat * sat)
        } else {
            lin_guess
        };
        base.push(SearchJob {
            spec,
            sizing,
            mode,
            gains,
            amplitude_deg: amplitude,
            guess_hz: guess,
            step: response::GUESS_STEP,
            known: None,
            slope: large.then_some(response::LARGE_SIGNAL_SLOPE),
            steps: response::search_steps(amplitude),
        });
    }
    eprintln!(
        "{} ±{amplitude}° searches ({} designs)",
        base.len(),
        designs.len()
    );
    let at = |steps: Option<SineSteps>| -> Vec<Option<response::SearchResult>> {
        let j: Vec<SearchJob<'_>> = base.iter().map(|j| SearchJob { steps, ..*j }).collect();
        response::search_many(&j)
            .into_iter()
            .map(Result::ok)
            .collect()
    };
    let dt10 = 1e-5;
    let tenth = SineSteps {
        window_s: dt10,
        window_safety: 0.01,
        transient_s: dt10,
        transient_safety: 0.015,
    };
    let t0 = std::time::Instant::now();
    let reference = at(Some(tenth));
    eprintln!("reference at 1e-5 s: {:.1} s", t0.elapsed().as_secs_f64());
    let mut candidates = vec![response::search_steps(amplitude).unwrap()];
    for w in env_list("WIN", &[6.67e-5, 1e-4, 1.33e-4]) {
        for t in env_list("TR", &[1e-4, 1.5e-4, 2e-4]) {
            candidates.push(SineSteps {
                window_s: w,
                window_safety: env_or("SAFETY_W", 0.1),
                transient_s: t,
                transient_safety: env_or("SAFETY_T", 0.15),
            });
        }
    }
    let mut adopted_max = 0.0f64;
    let mut outside_bracket_class = false;
    for (c, cand) in candidates.iter().enumerate() {
        let got = at(Some(*cand));
        let mut d: Vec<(f64, usize)> = Vec::new();
        let (mut runs, mut steps, mut n) = (0usize, 0usize, 0usize);
        for (i, (g, r)) in got.iter().zip(&reference).enumerate() {
            let (Some(g), Some(r)) = (g, r) else { continue };
            runs += g.runs;
            steps += g.steps;
            n += 1;
            if r.bandwidth_hz > 0.0 && r.bandwidth_hz < response::CEILING_HZ {
                d.push(((g.bandwidth_hz / r.bandwidth_hz - 1.0).abs(), i));
            }
        }
        d.sort_by(|a, b| a.0.total_cmp(&b.0));
        let q = |p: f64| 100.0 * d[((d.len() - 1) as f64 * p) as usize].0;
        let over = d.iter().filter(|x| x.0 > 5e-3).count();
        for &(e, i) in d.iter().filter(|x| x.0 > 5e-3) {
            let w = &base[i].spec.design;
            eprintln!(
                "  over 0.5 %: lead {} gear {} in {} out {} shaft {} lever {} {:?}: {:.3} % ({:?} vs {:?})",
                w.lead_mm,
                w.gear_ratio,
                w.input_piston_mm,
                w.output_piston_mm,
                w.shaft_mm,
                w.lever_mm,
                base[i].mode,
                100.0 * e,
                got[i].unwrap(),
                reference[i].unwrap()
            );
        }
        let (worst, wi) = *d.last().unwrap();
        if c == 0 {
            // Beyond 0.5 %, only the bracket class (docs/MODEL.md, round five): the two final
            // brackets overlap and the interpolated crossings sit apart inside them, within 1 %.
            for &(e, i) in d.iter().filter(|x| x.0 > 5e-3) {
                let (g, r) = (got[i].unwrap(), reference[i].unwrap());
                outside_bracket_class |= e > 1e-2 || g.lo_hz > r.hi_hz || r.lo_hz > g.hi_hz;
            }
        }
        let w = &base[wi];
        eprintln!(
            "{:60} median {:.3} p99 {:.3} max {:.3} % ({over} over 0.5 %; worst lead {} gear {} in {} out {} shaft {} lever {} {:?}: {:.4} vs {:.4} Hz); {:.2} runs {:.0} steps per search",
            steps_label(Variant::At(Some(*cand))),
            q(0.5),
            q(0.99),
            100.0 * worst,
            w.spec.design.lead_mm,
            w.spec.design.gear_ratio,
            w.spec.design.input_piston_mm,
            w.spec.design.output_piston_mm,
            w.spec.design.shaft_mm,
            w.spec.design.lever_mm,
            w.mode,
            got[wi].unwrap().bandwidth_hz,
            reference[wi].unwrap().bandwidth_hz,
            runs as f64 / n as f64,
            steps as f64 / n as f64,
        );
        if c == 0 {
            adopted_max = worst;
            // The reference itself on the 8 searches the adopted step moves most: against the
            // same search at 5e-6 s throughout (dt/20).
            let worst8: Vec<SearchJob<'_>> = d
                .iter()
                .rev()
                .take(8)
                .map(|&(_, i)| SearchJob {
                    steps: Some(tenth.scaled(0.5)),
                    ..base[i]
                })
                .collect();
            let finer = response::search_many(&worst8);
            let mut dr = 0.0f64;
            for (f, &(_, i)) in finer.iter().zip(d.iter().rev()) {
                let (f, r) = (f.as_ref().unwrap(), reference[i].unwrap());
                dr = dr.max((f.bandwidth_hz / r.bandwidth_hz - 1.0).abs());
            }
            eprintln!(
                "reference at 1e-5 s against 5e-6 s on the adopted step's 8 largest changes: max {:.3} %",
                100.0 * dr
            );
        }
    }
    // The conclusion on the grid's sample: the adopted ±4° step keeps every bandwidth within
    // the 0.5 %, or within 1 % where its final bracket overlaps the reference's (the
    // bracket class: since round eight's plant one search of the default sample is there with
    // either search step, 0.560 % adopted, 0.655 % with round seven's; before it, the
    // adopted steps' max was 0.373 %). Not asserted on explicit `DESIGNS`: on the searches a
    // step change moves most, the search's own 1 % bracket leaves some beyond 0.5 % at any step.
    if std::env::var_os("DESIGNS").is_none() {
        assert!(
            adopted_max < 5e-3 || !outside_bracket_class,
            "{adopted_max} beyond 0.5 % outside the bracket class"
        );
    }
}

/// Issue 16's count of where the searches' runs go (docs/MODEL.md, "How the search steps"):
/// the production searches (`bandwidths_many`, the tracking run as the ±20° search's first
/// point) of every `QUICK_EVERY`-th (default 37) feasible design of `examples/quick.toml`'s
/// grid with a lead ≥ `LEAD_MIN` mm (default 1, every lead) in the two modes, or of the
/// bench's spread with `SPREAD=1`: per amplitude the histogram of sine runs per search,
/// runs and plant steps per search, and with `DUMP=<file>` one line per (design, mode) —
/// the ±4° bandwidth, lo, hi, runs, then the same at ±20° — to compare two versions of the
/// search. Asserts every closed bracket hi/lo ≤ 1.01 with its bandwidth inside.
/// `cargo test --release --test search_transient_study search_runs_study -- --ignored
/// --nocapture` (≈ 1 min in release on 2 cores).
#[test]
#[ignore = "a study (≈ 1 min in release): run with --ignored --nocapture"]
fn search_runs_study() {
    let designs = if std::env::var_os("SPREAD").is_some() {
        sized_spread(1)
    } else {
        quick_designs(
            env_or("QUICK_EVERY", 37.0) as usize,
            env_or("LEAD_MIN", 1.0),
        )
    };
    let jobs = in_spread_modes(&designs);
    let tracked = tracking_many(&jobs);
    let mut gains = Vec::new();
    for &(s, z, m) in &jobs {
        gains.push(resolve_gains(s, z, m, None).ok());
    }
    let bj: Vec<BandwidthJob<'_>> = jobs
        .iter()
        .zip(&gains)
        .zip(&tracked)
        .filter_map(|((&(spec, sizing, mode), g), t)| {
            Some(BandwidthJob {
                spec,
                sizing,
                mode,
                gains: (*g)?,
                tracking: Some(t.as_ref().ok()?),
                nonlinear: true,
            })
        })
        .collect();
    let t0 = std::time::Instant::now();
    let found = response::bandwidths_many(&bj);
    eprintln!(
        "{} (design, mode) searched in {:.1} s",
        bj.len(),
        t0.elapsed().as_secs_f64()
    );
    let mut dump = String::new();
    let mut hist = [[0usize; 16]; 2];
    let (mut runs, mut steps, mut n) = ([0usize; 2], [0usize; 2], 0usize);
    for (j, b) in bj.iter().zip(&found) {
        let Ok(b) = b else { continue };
        let (Some(s), Some(l)) = (b.small_signal, b.large_signal) else {
            continue;
        };
        n += 1;
        let w = &j.spec.design;
        write!(
            dump,
            "{} {} {} {} {} {} {:?}",
            w.lead_mm,
            w.gear_ratio,
            w.input_piston_mm,
            w.output_piston_mm,
            w.shaft_mm,
            w.lever_mm,
            j.mode
        )
        .unwrap();
        for (k, r) in [s, l].iter().enumerate() {
            hist[k][r.runs.min(15)] += 1;
            runs[k] += r.runs;
            steps[k] += r.steps;
            if r.lo_hz > 0.0 && r.hi_hz < response::CEILING_HZ {
                assert!(
                    r.hi_hz / r.lo_hz <= response::BRACKET * (1.0 + 1e-12),
                    "{r:?}"
                );
                assert!(
                    r.bandwidth_hz >= r.lo_hz && r.bandwidth_hz <= r.hi_hz,
                    "{r:?}"
                );
            }
            write!(
                dump,
                " {} {} {} {}",
                r.bandwidth_hz, r.lo_hz, r.hi_hz, r.runs
            )
            .unwrap();
        }
        dump.push('\n');
    }
    for (k, name) in ["±4°", "±20°"].iter().enumerate() {
        let h: Vec<String> = hist[k]
            .iter()
            .enumerate()
            .filter(|x| *x.1 > 0)
            .map(|(r, c)| format!("{r}: {:.1} %", 100.0 * *c as f64 / n as f64))
            .collect();
        eprintln!(
            "{name}: {:.2} runs, {:.0} plant steps per search; runs {}",
            runs[k] as f64 / n as f64,
            steps[k] as f64 / n as f64,
            h.join(", ")
        );
    }
    if let Some(path) = std::env::var_os("DUMP") {
        std::fs::write(path, dump).expect("dump written");
    }
}
