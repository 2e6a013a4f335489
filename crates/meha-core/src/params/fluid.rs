//! The hydraulic fluid (config section `[fluid]`).

crate::param_struct! {
    /// Hydraulic fluid; defaults: Castrol Hyspin 32 (sec. 4.8, 4.9, 5.5).
    Fluid, section = "fluid" {
        /// Dynamic viscosity μ (Pa·s, default 0.02784; sec. 4.8).
        viscosity_pa_s: 0.02784, (ge 1e-5, 100.0, real);
        /// Density ρ (kg/m³, default 870; sec. 4.8).
        density_kg_per_m3: 870.0, (ge 100.0, 25000.0, real);
        /// Bulk modulus B_o (Pa, default 1.3e9; sec. 5.5).
        bulk_modulus_pa: 1.3e9, (ge 1e6, 1e12, real);
        /// Volumetric thermal expansion coefficient α_v (1/K, default 7e-4; sec. 4.9).
        thermal_expansion_per_k: 7e-4, (ge 0.0, 1.0, real);
    }
}
