//! Optional, decimated trace of a run into plain column vectors (for plots and the CLI's
//! CSV), plus the run's energy budget. Nothing is recorded unless a `Trace` is passed.

use serde::Serialize;

/// CSV header of a trace (units in the names).
pub const HEADER: [&str; 9] = [
    "t_s",
    "command_deg",
    "deflection_deg",
    "motor_speed_rad_per_s",
    "current_a",
    "voltage_v",
    "p_a_pa",
    "p_b_pa",
    "p_acc_pa",
];

/// Energy budget of one active MEHA over the scored window (J): electrical in = resistive +
/// friction + throttling + refeed + mechanical + the change of the stored energy (kinetic,
/// magnetic, hydraulic, accumulator). Closes on any run, periodic or not, to the scheme's
/// O(dt) splitting error (`tests/plant_validation.rs`: energy tests). Computed on every
/// scalar run, with or without a trace ([`simulate_with_energy`](super::simulate_with_energy)).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Energy {
    /// ∫ V I dt.
    pub electrical_j: f64,
    /// ∫ R I² dt.
    pub resistive_j: f64,
    /// Input-piston seals and drivetrain friction (at the motor).
    pub friction_input_j: f64,
    /// Output-piston friction (its share of all pistons on the lever).
    pub friction_output_j: f64,
    /// Channel, bypass and leakage throttling.
    pub throttling_j: f64,
    /// Throttling in the check valves while they refeed a side from the accumulator.
    pub refeed_j: f64,
    /// Work on the hinge moment (for the linear hinge spring, its stored energy's change).
    pub mechanical_j: f64,
    /// Change of the kinetic energy of motor and lever DOFs over the window.
    pub stored_kinetic_j: f64,
    /// Change of the magnetic energy ½ L I².
    pub stored_magnetic_j: f64,
    /// Change of the compressed fluid's energy Σ V p²/(2B).
    pub stored_hydraulic_j: f64,
    /// Change of the accumulator spring's energy (negative when it refeeds).
    pub stored_accumulator_j: f64,
}

impl Energy {
    /// Electrical in minus every booked term (J): the budget's residue.
    pub fn residual_j(&self) -> f64 {
        self.electrical_j
            - (self.resistive_j
                + self.friction_input_j
                + self.friction_output_j
                + self.throttling_j
                + self.refeed_j
                + self.mechanical_j
                + self.stored_kinetic_j
                + self.stored_magnetic_j
                + self.stored_hydraulic_j
                + self.stored_accumulator_j)
    }
}

/// Recorded columns; every `every`-th step is kept. Column names follow [`HEADER`].
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Trace {
    /// Keep every `every`-th step (≥ 1); set by the run from `max_points` if 0.
    pub every: usize,
    /// Target number of rows when `every` is 0 (default 5000).
    pub max_points: usize,
    /// Time (s).
    pub t_s: Vec<f64>,
    /// Command at the output (deg); motor commands converted with the exact geometry.
    pub command_deg: Vec<f64>,
    /// Deflection (deg).
    pub deflection_deg: Vec<f64>,
    /// Motor speed (rad/s).
    pub motor_speed_rad_per_s: Vec<f64>,
    /// Motor current (A).
    pub current_a: Vec<f64>,
    /// Applied voltage (V).
    pub voltage_v: Vec<f64>,
    /// Chamber pressure side A (Pa).
    pub p_a_pa: Vec<f64>,
    /// Chamber pressure side B (Pa).
    pub p_b_pa: Vec<f64>,
    /// Accumulator pressure (Pa).
    pub p_acc_pa: Vec<f64>,
    /// Motor angle (rad), not in the CSV.
    pub motor_angle_rad: Vec<f64>,
    /// Energy budget over the scored window.
    pub energy: Energy,
}

impl Trace {
    /// An empty trace keeping about `max_points` rows.
    pub fn with_max_points(max_points: usize) -> Self {
        Self {
            max_points,
            ..Self::default()
        }
    }

    /// Rows as arrays in [`HEADER`] order.
    pub fn rows(&self) -> impl Iterator<Item = [f64; 9]> + '_ {
        (0..self.t_s.len()).map(|i| {
            [
                self.t_s[i],
                self.command_deg[i],
                self.deflection_deg[i],
                self.motor_speed_rad_per_s[i],
                self.current_a[i],
                self.voltage_v[i],
                self.p_a_pa[i],
                self.p_b_pa[i],
                self.p_acc_pa[i],
            ]
        })
    }
}
