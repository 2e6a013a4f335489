//! The electric motor (config section `[motor]`).

crate::param_struct! {
    /// A brushless DC motor; defaults: Faulhaber 2232 S 024 BX4 (sec. 4.1, 5.4).
    Motor, section = "motor" {
        /// Terminal resistance R_a (Ω, default 12.4; sec. 5.4).
        resistance_ohm: 12.4, (ge 1e-3, 1e4, real);
        /// Terminal inductance L_a (H, default 440e-6; data-sheet value, not in the thesis).
        inductance_h: 440e-6, (ge 1e-7, 1.0, real);
        /// Torque constant K_t (Nm/A, default 0.0314; sec. 5.4).
        torque_constant_nm_per_a: 0.0314, (ge 1e-4, 10.0, real);
        /// Back-EMF constant K_e = K_m (V·s/rad, default 0.0314, equal to K_t in SI).
        back_emf_v_s_per_rad: 0.0314, (ge 1e-4, 10.0, real);
        /// Rotor inertia J_m (kg·m², default 0.52e-6; sec. 5.4).
        inertia_kg_m2: 0.52e-6, (ge 1e-10, 1.0, real);
        /// No-load speed (rpm, default 8890; Table 4-1).
        no_load_speed_rpm: 8890.0, (ge 1.0, 1e6, real);
        /// Motor mass (g, default 46; data-sheet class value, not in the thesis).
        mass_g: 46.0, (ge 0.1, 1e5, real);
        /// Motor outer diameter (mm, default 22; the "22" of 2232).
        diameter_mm: 22.0, (ge 1.0, 1000.0, real);
    }
}
