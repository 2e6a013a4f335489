//! Any text given as a grid file: parsing either fails with an error or yields a grid whose
//! first and last designs can be built and sized — never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use meha_explore::grid::Grid;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(grid) = Grid::from_toml_str(text, "fuzz") else {
        return;
    };
    if grid.is_empty() {
        return;
    }
    for index in [0, grid.len() - 1] {
        if let Ok(spec) = grid.spec_at(index) {
            // A feasible design's objectives are finite numbers in the report (an infeasible
            // one, e.g. a shaft wider than its piston, may report null where it has none).
            if let Ok(s) = meha_core::size(&spec)
                .map_err(drop)
                .and_then(|s| if s.feasible() { Ok(s) } else { Err(()) })
            {
                let report = meha_explore::sizing_report::sizing_json(&s);
                for key in [
                    "power_density_w_per_m3",
                    "mass_kg",
                    "volume_m3",
                    "stall_torque_nm",
                ] {
                    let v = report[key].as_f64();
                    assert!(v.is_some_and(f64::is_finite), "{key} = {v:?} for {text:?}");
                }
            }
        }
    }
});
