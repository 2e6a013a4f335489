//! The file format's rules: every kind of value and section, and every kind of bad input
//! with its message (file:line, key, value as written, what is allowed).

use super::*;
use std::path::Path;

fn parse(text: &str) -> Result<Schema, ConfigError> {
    Schema::parse(text, Path::new("g.toml"))
}

fn msg(text: &str) -> String {
    parse(text).unwrap_err().to_string()
}

/// Every case's message holds every wanted fragment.
fn check(cases: &[(&str, &[&str])]) {
    for (text, wants) in cases {
        let m = msg(text);
        for w in *wants {
            assert!(m.contains(w), "{text:?}: {m:?} lacks {w:?}");
        }
    }
}

#[test]
fn bad_inputs_name_line_key_and_what_is_allowed() {
    let cases: &[(&str, &[&str])] = &[
        (
            "[design]\nlead_m = 1\n",
            &["g.toml:2", "lead_m", "did you mean `lead_mm`"],
        ),
        (
            "[desing]\nlead_mm = 1\n",
            &["g.toml:1", "unknown section", "[design]"],
        ),
        (
            "[design]\nlead_mm = \"one\"\n",
            &["g.toml:2", "lead_mm = \"one\"", "a string"],
        ),
        (
            "[design]\nlead_mm = -1\n",
            &["g.toml:2", "lead_mm = -1", "[0.05, 50]"],
        ),
        ("[design]\nlead_mm = []\n", &["at least one value"]),
        (
            "[design]\nlead_mm = {start = 2, stop = 1, step = 0.5}\n",
            &["reversed"],
        ),
        (
            "[design]\nlead_mm = {start = 1, stop = 2, step = 0}\n",
            &["step must be > 0"],
        ),
        (
            "[design]\nlead_mm = {start = 1, stop = 2, step = -1}\n",
            &["step must be > 0"],
        ),
        (
            "[design]\nlead_mm = {start = 1, stop = 2}\n",
            &["`step` or `n`"],
        ),
        (
            "[design]\nlead_mm = {start = 1, stop = 2, n = 0}\n",
            &["n must be"],
        ),
        (
            "[design]\nlead_mm = {start = 1, stop = 1, n = 3}\n",
            &["empty range"],
        ),
        (
            "[design]\nlead_mm = {start = 1, stop = 2, nn = 3}\n",
            &["did you mean `n`"],
        ),
        ("[design]\nlead_mm = nan\n", &["finite"]),
        ("[design]\nlead_mm = inf\n", &["finite"]),
        ("[design]\nlead_mm = [1, 1]\n", &["repeat"]),
        ("[design]\nlead_mm = [1, \"x\"]\n", &["must be a number"]),
        ("[design]\nmotor_gear_teeth = 12.5\n", &["whole number"]),
        (
            "[design]\nlead_mm = 1\nlead_mm = 2\n",
            &["g.toml", "syntax"],
        ),
        ("[design\n", &["syntax"]),
        (
            "[objectives]\nmass_k = \"min\"\n",
            &["did you mean `mass_kg`"],
        ),
        (
            "[objectives]\nmass_kg = \"smallest\"\n",
            &["\"max\" or \"min\""],
        ),
        ("[objectives]\n", &["at least one objective"]),
        (
            "[[constraint]]\noutput = \"amplitude_ratio\"\n",
            &["`min` and/or `max`"],
        ),
        ("[[constraint]]\nmin = 1\n", &["needs `output`"]),
        (
            "[[constraint]]\noutput = \"x\"\nmin = 1\n",
            &["unknown output"],
        ),
        (
            "[[constraint]]\noutput = \"mass_kg\"\nmin = 2\nmax = 1\n",
            &["min is above max"],
        ),
        (
            "[simulation]\nmodes = [\"active-activ\"]\n",
            &["did you mean `active-active`"],
        ),
        ("[simulation]\nmodes = []\n", &["at least one mode"]),
        ("[simulation]\ndt_s = 0\n", &["(0, 10000]"]),
        (
            "[controller]\ngains = \"magic\"\n",
            &["\"auto\" or \"explicit\""],
        ),
        (
            "[output]\ndesigns = true\n",
            &["did you mean `designs_csv`"],
        ),
        ("[grid]\nname = \"a/b\"\n", &["grid name"]),
        ("lead_mm = 1\n", &["top-level key"]),
        (
            "[design]\ninput_static_friction_n = 10\ninput_kinetic_friction_n = 20\n",
            &["kinetic friction"],
        ),
    ];
    for (text, wants) in cases {
        let m = msg(text);
        for w in *wants {
            assert!(m.contains(w), "{text:?}: {m:?} lacks {w:?}");
        }
    }
}

#[test]
fn huge_axes_are_refused_before_allocating() {
    let m = msg("[design]\nlead_mm = { start = 0.05, stop = 50, step = 1e-9 }\n");
    assert!(m.contains("values on one axis"), "{m}");
    let m = msg("[design]\nlead_mm = { start = 0.05, stop = 50, n = 1e12 }\n");
    assert!(m.contains("n must be"), "{m}");
}

#[test]
fn grid_section_and_output() {
    let g = parse(
        "[grid]\nname = \"x\"\nbandwidth_criterion = false\ncavitation_criterion = false\n\
         [output]\ndesigns_csv = false\n\
         directory = \"d\"\n[objectives]\nmass_kg = \"min\"\nstall_torque_nm = \"max\"\n\
         [[constraint]]\noutput = \"active_damped_phase_lag_deg\"\nmax = 30\n",
    )
    .unwrap();
    assert_eq!(g.name(), "x");
    assert!(!g.output().designs_csv);
    assert_eq!(g.objectives()[0].name, "mass_kg");
    assert_eq!(g.objectives()[1].direction, Direction::Max);
    assert_eq!(g.constraints().len(), 1);
}

#[test]
fn variable_kinds_in_canonical_order() {
    let s = parse(
        "[search]\nmethod = \"nsga2\"\n[design]\nlever_mm = { min = 20, max = 30 }\n\
         motor_gear_teeth = { min = 10, max = 14, integer = true }\nlead_mm = [0.5, 1]\n\
         gear_ratio = { start = 1, stop = 2, n = 3 }\n",
    )
    .unwrap();
    let kinds: Vec<(&str, &Domain)> = s.variables().iter().map(|v| (v.key, &v.domain)).collect();
    assert_eq!(
        kinds,
        [
            ("lead_mm", &Domain::Values(vec![0.5, 1.0])),
            ("gear_ratio", &Domain::Values(vec![1.0, 1.5, 2.0])),
            (
                "motor_gear_teeth",
                &Domain::Integer {
                    min: 10.0,
                    max: 14.0
                }
            ),
            (
                "lever_mm",
                &Domain::Continuous {
                    min: 20.0,
                    max: 30.0
                }
            ),
        ]
    );
    assert_eq!(s.variables()[3].line, 4);
    assert_eq!(
        s.variables()[2].domain.values().unwrap(),
        [10.0, 11.0, 12.0, 13.0, 14.0]
    );
    assert_eq!(s.variables()[3].domain.values(), None);
    assert_eq!(s.variables()[3].domain.bounds(), (20.0, 30.0));
    // The design of the given values, the rest the base's.
    let spec = s.spec_with(&[1.0, 2.0, 12.0, 25.0]);
    assert_eq!(
        (
            spec.design.lead_mm,
            spec.design.gear_ratio,
            spec.design.motor_gear_teeth,
            spec.design.lever_mm
        ),
        (1.0, 2.0, 12.0, 25.0)
    );
    // An integer range is finite: a grid enumerates it.
    let s = parse("[design]\nidler_count = { min = 0, max = 2, integer = true }\n").unwrap();
    assert_eq!(s.variables()[0].domain.values().unwrap(), [0.0, 1.0, 2.0]);
}

#[test]
fn each_variable_kind_names_line_key_value_and_range() {
    check(&[
        // Continuous: only a search enumerates it not.
        (
            "[grid]\n[design]\nlead_mm = { min = 1, max = 2 }\n",
            &[
                "g.toml:3: [design] lead_mm = { min = 1, max = 2 }",
                "method = \"nsga2\"",
                "lattice",
            ],
        ),
        (
            "[search]\nmethod = \"nsga2\"\n[design]\nlead_mm = { min = 0.01, max = 2 }\n",
            &[
                "g.toml:4: [design] lead_mm = 0.01",
                "outside the allowed range [0.05, 50]",
            ],
        ),
        (
            "[search]\nmethod = \"nsga2\"\n[design]\nlead_mm = { min = 2, max = 60 }\n",
            &["g.toml:4", "lead_mm = 60", "[0.05, 50]"],
        ),
        (
            "[search]\nmethod = \"nsga2\"\n[design]\nlead_mm = { min = 2, max = 1 }\n",
            &[
                "g.toml:4",
                "lead_mm = { min = 2, max = 1 }",
                "reversed range",
            ],
        ),
        (
            "[search]\nmethod = \"nsga2\"\n[design]\nlead_mm = { min = 1, max = 1 }\n",
            &["empty range", "single number"],
        ),
        (
            "[search]\nmethod = \"nsga2\"\n[design]\nlead_mm = { min = 1 }\n",
            &["needs both `min` and `max`"],
        ),
        (
            "[design]\nlead_mm = { min = \"1\", max = 2 }\n",
            &[
                "g.toml:2",
                "lead_mm = \"1\"",
                "expected a number, found a string",
            ],
        ),
        (
            "[design]\nlead_mm = { min = 1, maks = 2 }\n",
            &["[design] lead_mm.maks", "did you mean `max`"],
        ),
        (
            "[design]\nlead_mm = { start = 1, stop = 2, max = 3 }\n",
            &["mixes a lattice"],
        ),
        ("[design]\nlead_mm = {}\n", &["empty table"]),
        // Integer.
        (
            "[search]\nmethod = \"nsga2\"\n[design]\nmotor_gear_teeth = { min = 10, max = 20 }\n",
            &["g.toml:4", "takes whole numbers", "integer = true"],
        ),
        (
            "[design]\nmotor_gear_teeth = { min = 10.5, max = 20, integer = true }\n",
            &[
                "g.toml:2",
                "motor_gear_teeth = 10.5",
                "whole number (allowed [6, 200] whole number)",
            ],
        ),
        (
            "[design]\nlever_mm = { min = 20.5, max = 30, integer = true }\n",
            &["g.toml:2", "whole-number bounds"],
        ),
        (
            "[design]\nmotor_gear_teeth = { min = 2, max = 20, integer = true }\n",
            &["motor_gear_teeth = 2", "outside the allowed range [6, 200]"],
        ),
        (
            "[design]\nidler_count = { min = 0, max = 2, integer = \"yes\" }\n",
            &["[design] idler_count.integer = \"yes\"", "true or false"],
        ),
        // Lists and lattices.
        (
            "[design]\nlead_mm = [1, 0.01]\n",
            &["g.toml:2", "lead_mm = 0.01", "[0.05, 50]"],
        ),
        (
            "[design]\nlead_mm = { start = 0.01, stop = 1, step = 0.5 }\n",
            &["lead_mm = 0.01", "[0.05, 50]"],
        ),
        (
            "[design]\nlead_mm = { start = 1, stop = 60, n = 2 }\n",
            &["lead_mm = 60", "[0.05, 50]"],
        ),
    ]);
}

#[test]
fn search_section() {
    let s = parse("").unwrap();
    assert_eq!(*s.search(), Search::default());
    assert_eq!(s.search().method, Method::Grid);
    let s = parse(
        "[design]\nlead_mm = { min = 0.5, max = 3 }\n[search]\nmethod = \"nsga2\"\n\
         population = 48\nevaluations = 16000\nseed = 7\n",
    )
    .unwrap();
    assert_eq!(
        *s.search(),
        Search {
            method: Method::Nsga2,
            population: 48,
            budget: Budget::Evaluations(16000),
            seed: 7,
            operators: Operators::default(),
            line: 4,
        }
    );
    let s = parse(
        "[design]\nlead_mm = { min = 0.5, max = 3 }\n[search]\nmethod = \"nsga2\"\n\
         crossover_eta = 15\ncrossover_probability = 1\nmutation_probability = 0.25\n\
         mutation_eta = 0\ntournament = \"rank\"\n",
    )
    .unwrap();
    assert_eq!(
        s.search().operators,
        Operators {
            crossover_probability: Some(1.0),
            crossover_eta: Some(15.0),
            mutation_probability: Some(0.25),
            mutation_eta: Some(0.0),
            tournament: Some(Tournament::Rank),
        }
    );
    let s = parse("[design]\nlead_mm = [1, 2]\n[search]\nmethod = \"nsga2\"\ngenerations = 3\n")
        .unwrap();
    assert_eq!(s.search().budget, Budget::Generations(3));
    assert_eq!(s.search().population, DEFAULT_POPULATION);
    let nsga2 = "[design]\nlead_mm = [1, 2]\n[search]\nmethod = \"nsga2\"\n";
    let with = |extra: &str| format!("{nsga2}{extra}");
    check(&[
        (
            "[search]\nmethod = \"nsga\"\n",
            &[
                "g.toml:2: [search] method = \"nsga\"",
                "did you mean `nsga2`",
                "\"grid\", \"nsga2\"",
            ],
        ),
        (
            "[search]\npopulation = 10\n",
            &[
                "g.toml:2: [search] population = 10",
                "applies to a search only",
            ],
        ),
        (
            "[search]\nmethod = \"grid\"\nseed = 1\n",
            &["[search] seed", "applies to a search only"],
        ),
        (
            "[search]\npopulaton = 10\n",
            &["g.toml:2", "did you mean `population`"],
        ),
        (
            &with("population = 2\n"),
            &["g.toml:5: [search] population = 2", "[4, 1000000]"],
        ),
        (
            &with("population = 10.0\n"),
            &["expected a whole number in [4, 1000000], found a float"],
        ),
        (
            &with("generations = 0\n"),
            &["[search] generations = 0", "[1, 1000000]"],
        ),
        (&with("generations = 5\nevaluations = 500\n"), &["not both"]),
        (
            &with("population = 50\nevaluations = 10\n"),
            &["[search] evaluations = 10", "population (50)"],
        ),
        (
            &with("seed = -1\n"),
            &["[search] seed = -1", "[0, 9223372036854775807]"],
        ),
        (&with("seed = \"x\"\n"), &["found a string"]),
        (
            &with("crossover_eta = 1e7\n"),
            &["g.toml:5: [search] crossover_eta = 1e7", "[0, 1e6]"],
        ),
        (
            &with("mutation_eta = -1\n"),
            &["g.toml:5: [search] mutation_eta = -1", "[0, 1e6]"],
        ),
        (
            &with("crossover_probability = 1.5\n"),
            &["g.toml:5: [search] crossover_probability = 1.5", "[0, 1]"],
        ),
        (
            &with("mutation_probability = nan\n"),
            &["[search] mutation_probability", "finite"],
        ),
        (
            &with("tournament = \"ranks\"\n"),
            &[
                "g.toml:5: [search] tournament = \"ranks\"",
                "did you mean `rank`",
                "\"dominance\", \"rank\"",
            ],
        ),
        (
            &with("crossover_eta = \"x\"\n"),
            &["expected a number in [0, 1e6], found a string"],
        ),
        (
            "[search]\nmethod = \"grid\"\ncrossover_eta = 15\n",
            &["[search] crossover_eta", "applies to a search only"],
        ),
        (
            "[search]\nmethod = \"nsga2\"\n",
            &[
                "g.toml:2: [search] method = \"nsga2\"",
                "at least one variable",
            ],
        ),
        ("search = 1\n", &["[search] is a table"]),
    ]);
}

#[test]
fn syntax_errors_are_file_line_and_a_duplicate_names_its_key() {
    assert_eq!(
        msg("[design]\nlead_mm = 1\nlead_mm = 2\n"),
        "g.toml:3: [design] lead_mm: TOML syntax error: duplicate key"
    );
    assert_eq!(
        msg("[design]\nlead_mm = 1\n[motor]\n[design]\n"),
        "g.toml:4: [design]: TOML syntax error: duplicate key"
    );
    assert_eq!(
        msg("lead_mm = 1\nlead_mm = 2\n"),
        "g.toml:2: lead_mm: TOML syntax error: duplicate key"
    );
    assert!(msg("[design\n").starts_with("g.toml:1: TOML syntax error: "));
    let m = msg("[design]\nlead_mm = [1,\n");
    assert!(m.starts_with("g.toml:2: TOML syntax error: "), "{m}");
}

#[test]
fn a_grid_refuses_a_search_file() {
    let s =
        parse("[design]\nlead_mm = { min = 1, max = 2 }\n[search]\nmethod = \"nsga2\"\n").unwrap();
    let e = crate::grid::Grid::from_schema(s).unwrap_err().to_string();
    assert!(
        e.starts_with("g.toml:4: [search] method = \"nsga2\""),
        "{e}"
    );
    let e = crate::config::parse_spec(
        "[design]\nlead_mm = { min = 1, max = 2 }\n[search]\nmethod = \"nsga2\"\n",
        Path::new("d.toml"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("d.toml:2: [design] lead_mm") && e.contains("a range to search"),
        "{e}"
    );
    let spec =
        crate::config::parse_spec("[design]\nlead_mm = [1.5]\n", Path::new("d.toml")).unwrap();
    assert_eq!(spec.design.lead_mm.to_bits(), 1.5f64.to_bits());
}

#[test]
fn model_choices_are_names_and_may_be_variables() {
    use meha_core::params::{ChannelLossModel, FrictionModel};
    let g = parse("[design]\nfriction_model = \"fixed\"\nchannel_loss_model = \"quadratic\"\n")
        .unwrap();
    assert_eq!(g.base().design.friction(), FrictionModel::Fixed);
    assert_eq!(
        g.base().design.channel_losses(),
        ChannelLossModel::Quadratic
    );
    assert_eq!(
        parse("").unwrap().base().design.friction(),
        FrictionModel::Seals
    );
    let g = parse("[design]\nfriction_model = [\"seals\", \"fixed\"]\n").unwrap();
    assert_eq!(g.variables().len(), 1);
    assert_eq!(
        g.variables()[0].domain,
        variables::Domain::Values(vec![1.0, 0.0])
    );
    check(&[
        (
            "[design]\nfriction_model = \"fixd\"\n",
            &[
                "g.toml:2: [design] friction_model = \"fixd\": unknown choice; did you mean \"fixed\"?",
                "(allowed one of \"fixed\", \"seals\")",
            ],
        ),
        (
            "[design]\nfriction_model = 1\n",
            &["expected a name, one of \"fixed\", \"seals\""],
        ),
        (
            "[design]\nfriction_model = [\"fixed\", \"fixed\"]\n",
            &["must not repeat a value"],
        ),
    ]);
}
