use super::command::interpolate;
use super::*;
use crate::sizing::size;
use approx::assert_relative_eq;

#[test]
fn series_interpolates_and_holds() {
    let t = [0.0, 1.0, 3.0];
    let v = [0.0, 10.0, -10.0];
    let mut c = 0;
    assert_relative_eq!(interpolate(&t, &v, &mut c, -1.0), 0.0);
    assert_relative_eq!(interpolate(&t, &v, &mut c, 0.5), 5.0);
    assert_relative_eq!(interpolate(&t, &v, &mut c, 2.0), 0.0);
    assert_relative_eq!(interpolate(&t, &v, &mut c, 9.0), -10.0);
}

#[test]
fn tracking_is_physical_and_sine_only_metrics_are_set() {
    let spec = Spec::prototype();
    let sz = size(&spec).unwrap();
    let m = tracking(&spec, &sz, Mode::ActiveActive).unwrap();
    assert!(m.rise_time_s.is_none() && m.overshoot_deg.is_none() && m.settling_time_s.is_none());
    let ar = m.amplitude_ratio.unwrap();
    assert!(ar > 0.9 && ar < 1.1, "{ar}");
    assert!(m.phase_lag_deg.unwrap() > 0.0);
    assert!(m.min_pressure_pa > 0.0 && m.peak_pressure_pa > m.min_pressure_pa);
    assert!(m.energy_per_period_j.unwrap() > 0.0);
    assert!(m.peak_voltage_v <= spec.limits.supply_voltage_v);
}

#[test]
fn bad_scenario_values_name_key_and_range() {
    let spec = Spec::prototype();
    let sz = size(&spec).unwrap();
    let run = Run::new(
        Scenario::Sine {
            amplitude: 20.0,
            unit: CommandUnit::Deg,
            frequency_hz: -1.0,
            duration_s: None,
            start: SineStart::Crest,
        },
        Mode::Single,
    );
    let msg = simulate(&spec, &sz, &run, None).unwrap_err().to_string();
    assert!(
        msg.contains("frequency_hz") && msg.contains("-1") && msg.contains("(0, 1000]"),
        "{msg}"
    );
    let mut run = Run::new(
        Scenario::Step {
            amplitude: 5.0,
            unit: CommandUnit::Deg,
            at_s: 0.0,
            duration_s: None,
        },
        Mode::Single,
    );
    run.fault_at_s = Some(0.1);
    assert!(
        simulate(&spec, &sz, &run, None)
            .unwrap_err()
            .to_string()
            .contains("active-active")
    );
}
