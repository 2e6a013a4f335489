//! Reference cases shared by the integration tests and the benches: one constructor per case,
//! so every test and bench means the same design when it says "prototype".

use meha_core::Spec;

/// The thesis prototype (Faulhaber 2232BX4, lead 1 mm, gear ratio 2, 6/3 mm output piston,
/// 23.33 mm lever) with its test load.
pub fn prototype() -> Spec {
    Spec::prototype()
}

/// A spread of designs around the prototype (lead, gear ratio, output piston, shaft, lever),
/// deterministic, for benches and sweeps.
pub fn spread(n: usize) -> Vec<Spec> {
    let leads = [0.5, 1.0, 1.5, 2.0];
    let ratios = [1.0, 1.5, 2.0, 2.5, 3.0];
    let pistons = [5.0, 6.0, 7.0, 8.0];
    let levers = [18.0, 23.33, 28.0, 35.0];
    (0..n)
        .map(|i| {
            let mut s = Spec::prototype();
            s.design.lead_mm = leads[i % leads.len()];
            s.design.gear_ratio = ratios[(i / 4) % ratios.len()];
            s.design.output_piston_mm = pistons[(i / 20) % pistons.len()];
            s.design.shaft_mm = s.design.output_piston_mm / 2.0;
            s.design.lever_mm = levers[(i / 80) % levers.len()];
            s
        })
        .collect()
}

/// The six design axes of the examples' grids, in their order (lead outermost, lever
/// innermost), as `[design]` keys and `designs.csv` columns.
pub const DESIGN_AXES: [&str; 6] = [
    "lead_mm",
    "gear_ratio",
    "input_piston_mm",
    "output_piston_mm",
    "shaft_mm",
    "lever_mm",
];

/// The prototype with the design axes [`DESIGN_AXES`] set to `values`, in that order (fewer
/// values set the first ones).
pub fn design_spec(values: &[f64]) -> Spec {
    let mut s = Spec::prototype();
    for (key, &v) in DESIGN_AXES.iter().zip(values) {
        assert!(s.set("design", key, v), "no key {key}");
    }
    s
}

/// The designs of a studies' `DESIGNS` list, "lead,gear,input,output,shaft,lever;…" (the
/// axes of [`DESIGN_AXES`]), each with its sizing; those that do not size are left out.
pub fn designs_listed(list: &str) -> Vec<(Spec, meha_core::Sizing)> {
    list.split(';')
        .filter_map(|d| {
            let v: Vec<f64> = d.split(',').map(|x| x.trim().parse().unwrap()).collect();
            let s = design_spec(&v);
            let z = meha_core::size(&s).ok()?;
            Some((s, z))
        })
        .collect()
}

/// Every `every`-th design of `examples/quick.toml`'s grid — the prototype with its six design
/// axes, lead outermost, lever innermost — among those `keep` accepts (it sees lead, gear
/// ratio, input piston, output piston, shaft, lever in mm / –), that sizes and is feasible
/// (the explorer's `ok` rows are simulated, the infeasible ones not). The searches' studies
/// (docs/MODEL.md "How the search steps", "Step of the search runs") draw their cuts from it.
pub fn quick_grid(every: usize, keep: impl Fn([f64; 6]) -> bool) -> Vec<(Spec, meha_core::Sizing)> {
    let axis = |start: f64, stop: f64, step: f64| -> Vec<f64> {
        let n = ((stop - start) / step).round() as usize;
        (0..=n).map(|i| start + step * i as f64).collect()
    };
    let mut out = Vec::new();
    let mut k = 0usize;
    for lead in axis(1.0, 3.0, 0.25) {
        for gear in axis(1.25, 3.5, 0.25) {
            for input in axis(5.0, 7.0, 0.5) {
                for output in axis(5.0, 8.0, 0.5) {
                    for shaft in axis(2.5, 3.5, 0.25) {
                        for lever in [20.0, 21.5, 23.33, 25.0, 27.5, 30.0] {
                            let d = [lead, gear, input, output, shaft, lever];
                            if !keep(d) {
                                continue;
                            }
                            k += 1;
                            if !k.is_multiple_of(every) {
                                continue;
                            }
                            let s = design_spec(&d);
                            let Ok(z) = meha_core::size(&s) else { continue };
                            if z.feasible() {
                                out.push((s, z));
                            }
                        }
                    }
                }
            }
        }
    }
    out
}

/// The workspace root (where `examples/` lives).
pub fn workspace_root() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The `meha-explore` binary the end-to-end tests run: the release build users run, (re)built
/// once per test process into the running test's target directory (`target/release/`).
///
/// `CARGO_BIN_EXE_*` only exists inside the package that owns a binary; this root package
/// uses `meha-explore` as a library, so it asks cargo to build the binary. Always the release
/// profile, whatever the test's: `cargo build -p meha-explore` resolves features apart from the
/// root package's test build, so a dev-profile binary was a second compile of meha-core and
/// meha-explore anyway, and the release binary is the one `.ci/python.sh`
/// builds next — one compile serves both, and the end-to-end runs go at full speed.
pub fn meha_explore_bin() -> std::path::PathBuf {
    static BIN: std::sync::OnceLock<std::path::PathBuf> = std::sync::OnceLock::new();
    BIN.get_or_init(|| {
        let exe = std::env::current_exe().expect("test executable path");
        // target/<profile>/deps/<test> → target/
        let target = exe
            .parent()
            .and_then(std::path::Path::parent)
            .and_then(std::path::Path::parent)
            .expect("test executable in target/<profile>/deps")
            .to_owned();
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let status = std::process::Command::new(cargo)
            .args([
                "build",
                "--quiet",
                "--locked",
                "--release",
                "-p",
                "meha-explore",
                "--bin",
                "meha-explore",
            ])
            .env("CARGO_TARGET_DIR", &target)
            .current_dir(workspace_root())
            .status()
            .expect("run cargo build for meha-explore");
        assert!(
            status.success(),
            "cargo build --release -p meha-explore failed"
        );
        let bin = target
            .join("release")
            .join(format!("meha-explore{}", std::env::consts::EXE_SUFFIX));
        assert!(bin.exists(), "{} not built", bin.display());
        bin
    })
    .clone()
}

pub mod cli;
pub mod plant_cases;

/// The data JSON embedded in `dir/report.html` (the figures and every number the page
/// shows; the provenance table's timings are outside it), or `None` without a report.
pub fn report_data(dir: &std::path::Path) -> Option<String> {
    let html = std::fs::read_to_string(dir.join("report.html")).ok()?;
    let start = html.find("<script type=\"application/json\" id=\"meha-data\">")?;
    let rest = &html[start..];
    let open = rest.find('>')? + 1;
    let close = rest.find("</script>")?;
    Some(rest[open..close].to_owned())
}

/// Run the `meha-explore` binary with `args` in `cwd`.
pub fn run_meha_explore(args: &[&str], cwd: &std::path::Path) -> std::process::Output {
    std::process::Command::new(meha_explore_bin())
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("run meha-explore")
}
