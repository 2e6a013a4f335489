//! The control-surface load (config sections `[load]` and the optional `[aero]`).

crate::param_struct! {
    /// The load at the actuator output: a linear hinge moment and the surface inertia.
    Load, section = "load" {
        /// Hinge-moment slope K_aero (Nm/deg, default 0.2; Table 2-2. The NGC surface of
        /// Table 2-1 is 0.17). Ignored when an `[aero]` section is given (eq. 2-7 then sets it).
        hinge_moment_slope_nm_per_deg: 0.2, (ge 0.0, 1e4, real);
        /// Control-surface inertia about the hinge I (kg·m², default 0.015; sec. 5.4 — Table
        /// 2-2's 0.0015 is a misprint).
        inertia_kg_m2: 0.015, (ge 0.0, 1e4, real);
    }
}

crate::param_struct! {
    /// A control surface whose hinge-moment slope follows from eqs. 2-1..2-7. Defaults: a
    /// surface at M 0.35 at sea level (the NGC case of sec. 2.2); the geometry is illustrative.
    Aero, section = "aero" {
        /// Mach number M (–, default 0.35; sec. 2.2).
        mach: 0.35, (ge 0.01, 10.0, real);
        /// Speed of sound c (m/s, default 340.29; sec. 2.2).
        speed_of_sound_m_per_s: 340.29, (ge 1.0, 2000.0, real);
        /// Air density ρ_a (kg/m³, default 1.225; sec. 2.2).
        air_density_kg_per_m3: 1.225, (ge 1e-4, 100.0, real);
        /// Control-surface area S_surface (m², default 0.01).
        surface_area_m2: 0.01, (ge 1e-6, 1e3, real);
        /// Control-surface aspect ratio AR (–, default 3).
        aspect_ratio: 3.0, (ge 0.01, 100.0, real);
        /// Mean aerodynamic chord c_MAC (m, default 0.06).
        mean_chord_m: 0.06, (ge 1e-4, 100.0, real);
        /// Hinge-line position from the leading edge x_HL (m, default 0.0).
        hinge_line_m: 0.0, (ge -100.0, 100.0, real);
        /// Angle of attack α (deg, default 0; sec. 2.1 assumes it negligible).
        angle_of_attack_deg: 0.0, (ge -90.0, 90.0, real);
    }
}
