//! The load case to meet (config section `[requirement]`).

crate::param_struct! {
    /// The required motion: ±amplitude at a frequency (Table 2-1: ±20° at 3 Hz).
    Requirement, section = "requirement" {
        /// Maximum deflection δ_max (deg, default 20; Table 2-1).
        amplitude_deg: 20.0, (ge 0.01, 80.0, real);
        /// Frequency at full deflection (Hz, default 3; Table 2-1).
        frequency_hz: 3.0, (ge 0.01, 1000.0, real);
        /// Nominal reduction ratio the prototype was designed for (–, default 110; sec. 4.2).
        /// Used only for the thesis's studies (Table 4-3, 4-5) and eq. 6-7.
        design_reduction_ratio: 110.0, (ge 1.0, 1e5, real);
    }
}
