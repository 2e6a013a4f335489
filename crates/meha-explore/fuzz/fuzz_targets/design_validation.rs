//! Arbitrary values written into arbitrary fields of a design: `size` either rejects the
//! design with an error naming the field, or sizes it — a feasible design with a finite,
//! positive power density, mass and volume; never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use meha_core::Spec;

fuzz_target!(|data: &[u8]| {
    let mut spec = Spec::prototype();
    let sections = Spec::numeric_sections();
    for chunk in data.chunks_exact(10) {
        let (section, fields) = sections[usize::from(chunk[0]) % sections.len()];
        let field = &fields[usize::from(chunk[1]) % fields.len()];
        let mut bytes = [0u8; 8];
        bytes.copy_from_slice(&chunk[2..10]);
        spec.set(section, field.key, f64::from_le_bytes(bytes));
    }
    match meha_core::size(&spec) {
        Err(e) => assert!(!e.to_string().is_empty()),
        Ok(s) if s.feasible() => {
            assert!(
                s.power_density_w_per_m3.is_finite() && s.power_density_w_per_m3 > 0.0,
                "{spec:?}"
            );
            assert!(s.mass_kg.is_finite() && s.mass_kg > 0.0, "{spec:?}");
            assert!(s.volume_m3.is_finite() && s.volume_m3 > 0.0, "{spec:?}");
        }
        // Infeasible: a result with its violations; no number is promised.
        Ok(s) => assert!(!s.violations.is_empty()),
    }
});
