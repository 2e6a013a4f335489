//! Limits a design is checked against (config section `[limits]`).

crate::param_struct! {
    /// Component ratings and supply limits. Values the thesis never gives are marked.
    Limits, section = "limits" {
        /// Supply voltage limit of the motor controller (V, default 28; sec. 4.2).
        supply_voltage_v: 28.0, (ge 0.1, 1e4, real);
        /// Current limit of the motor controller (A, default 3; Table 4-1).
        current_limit_a: 3.0, (ge 0.01, 1e4, real);
        /// Ballscrew rated static load (N, default 1200; sec. 4.3).
        ballscrew_static_load_n: 1200.0, (ge 1.0, 1e7, real);
        /// Ballscrew rated dynamic load (N, default 680; sec. 4.3).
        ballscrew_dynamic_load_n: 680.0, (ge 1.0, 1e7, real);
        /// Ballscrew shaft speed limit (rpm, default 4000; sec. 4.3).
        ballscrew_speed_limit_rpm: 4000.0, (ge 1.0, 1e6, real);
        /// Ballscrew support-bearing rated static load (N, default 440; NTN 686, eq. 4-7).
        bearing_static_load_n: 440.0, (ge 1.0, 1e7, real);
        /// Seal pressure rating (MPa, default 30; never given: o-ring class, above 20.9 MPa).
        seal_pressure_mpa: 30.0, (ge 0.01, 1e4, real);
        /// Casing material strength (MPa, default 1000; PH17-4, Table 4-7).
        casing_strength_mpa: 1000.0, (ge 0.1, 1e5, real);
        /// Lever-arm material yield strength (MPa, default 1000; PH17-4, sec. 5.1).
        lever_strength_mpa: 1000.0, (ge 0.1, 1e5, real);
        /// Gear tensile strength (MPa, default 1000; steel, sec. 4.4).
        gear_strength_mpa: 1000.0, (ge 0.1, 1e5, real);
        /// Minimum gear contact ratio (–, default 1.2; sec. 3.5).
        min_contact_ratio: 1.2, (ge 0.0, 10.0, real);
        /// Minimum lever-arm length (mm, default 20; sec. 4.6).
        min_lever_mm: 20.0, (ge 0.0, 1000.0, real);
        /// Reference (filling) temperature T_0 (°C, default 25; sec. 4.9).
        temperature_nominal_c: 25.0, (ge -273.15, 1000.0, real);
        /// Minimum operating temperature T_min (°C, default −40; sec. 4.9).
        temperature_min_c: -40.0, (ge -273.15, 1000.0, real);
        /// Maximum operating temperature T_max (°C, default 70; sec. 4.9).
        temperature_max_c: 70.0, (ge -273.15, 1000.0, real);
    }
}
