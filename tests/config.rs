//! The configuration file: the preset is the paper's Table 1, and every malformed input is rejected
//! with an error that names the offending field.

use gearscope::config::parameter_table::{self, Kind, Limit, ParamSpec, PARAMETERS};
use gearscope::config::{self, PAPER_PRESET_TOML};
use gearscope::Params;

mod common;

/// Table 1's values pass through mm/GPa/… → SI and back: 1e-12 relative is a few roundings.
fn rel_close(a: f64, b: f64) -> bool {
    common::close(a, b, 1e-12)
}

#[test]
fn preset_file_is_the_papers_table_1() {
    let p = config::parse(PAPER_PRESET_TOML).expect("preset parses");
    let d = Params::default();
    // mm/deg/GPa → SI conversions round at the last bit, so compare relatively.
    assert!(rel_close(p.geometry.module, 5e-3));
    assert!(rel_close(p.geometry.tip_rounding_radius, 0.05 * 5e-3));
    assert!(rel_close(p.geometry.normal_backlash, 0.0725 * 5e-3));
    assert!(rel_close(
        p.geometry.pressure_angle,
        d.geometry.pressure_angle
    ));
    assert_eq!(p.pinion.teeth, 20);
    assert_eq!(p.gear.teeth, 20);
    assert!(rel_close(p.pinion.bearing_stiffness, 2e8));
    assert!(rel_close(p.gear.bearing_stiffness, 3e8));
    assert!(rel_close(p.drive.input_stiffness, 7596.0));
    assert!(rel_close(p.drive.brake_torque, 1000.0));
    assert!(rel_close(p.mesh.damping, 700.0));
    assert!(rel_close(p.material.youngs_modulus, 206e9));
    assert_eq!(
        config::to_toml(&p).map(|t| config::parse(&t).is_ok()).ok(),
        Some(true)
    );
}

#[test]
fn the_papers_parameters_validate() {
    config::validate(&Params::default()).expect("Table 1 is valid");
}

#[test]
fn keys_left_out_take_the_papers_values() {
    let p = config::parse("[pinion]\nteeth = 25\n").expect("partial config");
    assert_eq!(p.pinion.teeth, 25);
    assert_eq!(p.gear.teeth, 20);
    assert!(rel_close(p.pinion.bearing_stiffness, 2e8));
    assert!(rel_close(p.gear.bearing_stiffness, 3e8));
}

#[test]
fn saved_toml_round_trips() {
    let mut params = Params::default();
    params.gear.teeth = 43;
    params.pinion.teeth = 17;
    params.pinion.profile_shift = 0.3;
    params.gear.profile_shift = -0.1;
    let back = config::parse(&config::to_toml(&params).unwrap()).unwrap();
    assert_eq!(back.gear.teeth, 43);
    assert!(rel_close(back.pinion.profile_shift, 0.3));
    assert!(rel_close(back.geometry.module, params.geometry.module));
}

/// (description, TOML, text the error must contain: the field's key).
const MALFORMED: &[(&str, &str, &str)] = &[
    (
        "negative module",
        "[geometry]\nmodule_mm = -5.0",
        "geometry.module_mm",
    ),
    (
        "zero module",
        "[geometry]\nmodule_mm = 0.0",
        "geometry.module_mm",
    ),
    (
        "NaN module",
        "[geometry]\nmodule_mm = nan",
        "geometry.module_mm",
    ),
    (
        "infinite face width",
        "[geometry]\nface_width_mm = inf",
        "geometry.face_width_mm",
    ),
    (
        "zero face width",
        "[geometry]\nface_width_mm = 0",
        "geometry.face_width_mm",
    ),
    (
        "pressure angle too small",
        "[geometry]\npressure_angle_deg = 2.0",
        "geometry.pressure_angle_deg",
    ),
    (
        "pressure angle too large",
        "[geometry]\npressure_angle_deg = 60.0",
        "geometry.pressure_angle_deg",
    ),
    (
        "zero tip rounding",
        "[geometry]\ntip_rounding_radius_mm = 0.0",
        "geometry.tip_rounding_radius_mm",
    ),
    (
        "tip rounding too large",
        "[geometry]\ntip_rounding_radius_mm = 3.0",
        "geometry.tip_rounding_radius_mm",
    ),
    (
        "negative backlash",
        "[geometry]\nnormal_backlash_mm = -0.1",
        "geometry.normal_backlash_mm",
    ),
    (
        "dedendum below addendum",
        "[geometry]\nrack_dedendum_factor = 0.9",
        "geometry.rack_dedendum_factor",
    ),
    (
        "rack root radius too big",
        "[geometry]\nrack_root_radius_factor = 0.9",
        "geometry.rack_root_radius_factor",
    ),
    ("undercut pinion", "[pinion]\nteeth = 12", "pinion.teeth"),
    (
        "undercut gear with negative shift",
        "[gear]\nteeth = 18\nprofile_shift = -0.5",
        "gear.teeth",
    ),
    ("too few teeth", "[pinion]\nteeth = 3", "pinion.teeth"),
    ("negative teeth", "[pinion]\nteeth = -20", "teeth"),
    (
        "zero pinion mass",
        "[pinion]\nmass_kg = 0.0",
        "pinion.mass_kg",
    ),
    (
        "negative gear inertia",
        "[gear]\ninertia_kg_m2 = -0.0019",
        "gear.inertia_kg_m2",
    ),
    (
        "zero bearing stiffness",
        "[pinion]\nbearing_stiffness_n_per_m = 0.0",
        "pinion.bearing_stiffness_n_per_m",
    ),
    (
        "negative bearing damping",
        "[gear]\nbearing_damping_n_s_per_m = -1.0",
        "gear.bearing_damping_n_s_per_m",
    ),
    (
        "shaft larger than root",
        "[gear]\nshaft_radius_mm = 45.0",
        "gear.shaft_radius_mm",
    ),
    (
        "zero shaft radius",
        "[pinion]\nshaft_radius_mm = 0.0",
        "pinion.shaft_radius_mm",
    ),
    (
        "Poisson ratio 0.5",
        "[material]\npoisson_ratio = 0.5",
        "material.poisson_ratio",
    ),
    (
        "negative Young's modulus",
        "[material]\nyoungs_modulus_gpa = -206",
        "material.youngs_modulus_gpa",
    ),
    (
        "unknown plane model",
        "[material]\nplane_model = \"axisymmetric\"",
        "plane_model",
    ),
    (
        "zero input stiffness",
        "[drive]\ninput_stiffness_n_m_per_rad = 0",
        "drive.input_stiffness_n_m_per_rad",
    ),
    (
        "zero output inertia",
        "[drive]\noutput_inertia_kg_m2 = 0",
        "drive.output_inertia_kg_m2",
    ),
    (
        "negative shaft damping",
        "[drive]\noutput_damping_n_m_s_per_rad = -0.04",
        "drive.output_damping_n_m_s_per_rad",
    ),
    (
        "zero brake torque",
        "[drive]\nbrake_torque_n_m = 0",
        "drive.brake_torque_n_m",
    ),
    (
        "NaN brake torque",
        "[drive]\nbrake_torque_n_m = nan",
        "drive.brake_torque_n_m",
    ),
    (
        "negative mesh damping",
        "[mesh]\ndamping_n_s_per_m = -700",
        "mesh.damping_n_s_per_m",
    ),
    (
        "friction coefficient 1.5",
        "[mesh]\nfriction_coefficient = 1.5",
        "mesh.friction_coefficient",
    ),
    (
        "negative friction",
        "[mesh]\nfriction_coefficient = -0.05",
        "mesh.friction_coefficient",
    ),
    ("unknown key", "[mesh]\nfriction = 0.05", "friction"),
    ("unknown section", "[bearings]\nstiffness = 1e8", "bearings"),
    (
        "string for a number",
        "[pinion]\nmass_kg = \"heavy\"",
        "mass_kg",
    ),
    ("section as a value", "pinion = 20", "pinion"),
    (
        "contact ratio below 1",
        "[geometry]\nrack_addendum_factor = 0.5\nrack_dedendum_factor = 0.8",
        "contact ratio",
    ),
    (
        "profile shift too large",
        "[gear]\nprofile_shift = 2.0",
        "gear.profile_shift",
    ),
    ("TOML syntax error", "[geometry\nmodule_mm = 5", "geometry"),
];

#[test]
fn every_malformed_config_is_rejected_naming_its_field() {
    assert!(MALFORMED.len() >= 25);
    let mut failures = Vec::new();
    for (what, toml, field) in MALFORMED {
        match config::parse(toml) {
            Ok(_) => failures.push(format!("{what}: accepted")),
            Err(e) => {
                let msg = e.report();
                if !msg.contains(field) {
                    failures.push(format!("{what}: error does not name `{field}`: {msg}"));
                }
                assert!(e.is_bad_input(), "{what}: not reported as bad input: {msg}");
                for f in e.fields() {
                    assert!(!f.allowed.is_empty(), "{what}: no allowed range in {msg}");
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn out_of_range_errors_state_value_and_allowed_range() {
    let err = config::parse("[mesh]\nfriction_coefficient = 1.5").unwrap_err();
    assert_eq!(
        err.to_string(),
        "mesh.friction_coefficient = 1.5 is out of range: [0, 1)"
    );
    // Undercut limit by hand: z_min = 2 (h_f* − ρ_f* (1 − sin α) + e/m − x) / sin² α with the
    // backlash infeed e = (j_n/2)/(2 sin α): 2 (1.25 − 0.38·0.65798 + 0.05299)/0.116978 = 18.006.
    let err = config::parse("[pinion]\nteeth = 18")
        .unwrap_err()
        .to_string();
    assert!(err.contains(">= 19 (undercut limit"), "{err}");
    assert!(config::parse("[pinion]\nteeth = 19").is_ok());
}

/// The TOML line that sets `spec` to `shown` (in the key's unit).
fn toml_setting(spec: &ParamSpec, shown: f64) -> String {
    let (section, name) = spec.key.split_once('.').unwrap();
    let value = match spec.kind {
        Kind::Integer => format!("{}", shown as i64),
        // A per-tooth list: the value on every tooth of the paper's 20.
        Kind::ToothList(_) => format!("[{}]", vec![format!("{shown:?}"); 20].join(", ")),
        _ => format!("{shown:?}"),
    };
    format!("[{section}]\n{name} = {value}\n")
}

/// The keys whose *range* error (the table's allowed text) a parse result carries.
fn range_errors_of(result: &gearscope::Result<Params>, spec: &ParamSpec) -> usize {
    let allowed = spec.allowed(&Params::default());
    match result {
        Ok(_) => 0,
        Err(e) => e
            .fields()
            .iter()
            .filter(|f| f.field == spec.key && f.allowed.contains(&allowed))
            .count(),
    }
}

#[test]
fn every_keys_range_is_enforced_at_both_ends() {
    // Generated from the parameter table, not a hand list: for every number parameter, a value
    // just outside each end of its range is refused naming the key, and a value at (closed) or
    // just inside (open) the end is not refused by the range check.
    let defaults = Params::default();
    let mut checked = 0;
    let mut failures = Vec::new();
    let numbers: Vec<&ParamSpec> = PARAMETERS
        .iter()
        .filter(|s| !matches!(s.kind, Kind::Choice(_) | Kind::Path(_)))
        .collect();
    for spec in numbers.iter().copied() {
        for (bound, sign) in [(&spec.min, -1.0), (&spec.max, 1.0)] {
            let v = bound
                .value(&defaults)
                .expect("every number parameter is bounded");
            let step = match spec.kind {
                Kind::Integer => 1.0,
                _ => (v.abs() * 1e-6).max(1e-9),
            };
            let (outside, inside) = if bound.open {
                (v, v - sign * step)
            } else {
                (v + sign * step, v)
            };
            let refused = config::parse(&toml_setting(spec, outside));
            if range_errors_of(&refused, spec) != 1 {
                failures.push(format!(
                    "{} = {outside}: not refused by its range: {refused:?}",
                    spec.key
                ));
            }
            let accepted = config::parse(&toml_setting(spec, inside));
            if range_errors_of(&accepted, spec) != 0 {
                failures.push(format!(
                    "{} = {inside}: refused by its range: {accepted:?}",
                    spec.key
                ));
            }
            checked += 1;
            if let Limit::Derived(_, why, _) = bound.limit {
                // A derived end names the field it follows from.
                assert!(spec.allowed(&defaults).contains(why), "{}", spec.key);
            }
        }
        for bad in ["nan", "inf", "-inf"] {
            let (section, name) = spec.key.split_once('.').unwrap();
            let bad = match spec.kind {
                Kind::ToothList(_) => format!("[{}]", vec![bad; 20].join(", ")),
                _ => bad.to_string(),
            };
            let result = config::parse(&format!("[{section}]\n{name} = {bad}\n"));
            match result {
                Err(e) if e.fields().iter().any(|f| f.field == spec.key) => {}
                other => failures.push(format!("{} = {bad}: {other:?}", spec.key)),
            }
        }
    }
    assert_eq!(checked, 2 * numbers.len());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn a_file_with_several_bad_fields_reports_every_one_of_them() {
    let text = "[geometry]\nmodule_mm = -5\nface_width_mm = nan\n\
                [pinion]\nteeth = 3\nwings = 2\n[mesh]\nfriction_coefficient = 1.5\n";
    let err = config::parse(text).unwrap_err();
    let fields: Vec<&str> = err.fields().iter().map(|f| f.field.as_str()).collect();
    for key in [
        "geometry.module_mm",
        "geometry.face_width_mm",
        "pinion.teeth",
        "pinion.wings",
        "mesh.friction_coefficient",
    ] {
        assert!(fields.contains(&key), "{key} missing from {fields:?}");
    }
    assert_eq!(fields.len(), 5, "{fields:?}");
    assert!(
        err.to_string().starts_with("5 invalid parameters:"),
        "{err}"
    );
}

#[test]
fn the_preset_file_is_the_table_written_out_with_the_papers_values() {
    assert_eq!(
        PAPER_PRESET_TOML,
        config::to_toml(&Params::default()).unwrap(),
        "regenerate with `gearscope parameters --toml > assets/presets/vedmar_andersson_2003.toml`"
    );
    assert_eq!(config::parse(PAPER_PRESET_TOML).unwrap(), Params::default());
}

#[test]
fn the_readme_parameter_table_is_the_one_the_table_generates() {
    let readme = include_str!("../docs/parameters.md");
    let begin = "<!-- parameters:begin (gearscope parameters --markdown) -->\n";
    let end = "<!-- parameters:end -->";
    let start = readme
        .find(begin)
        .expect("docs/parameters.md has the parameter table markers")
        + begin.len();
    let stop = readme[start..].find(end).expect("end marker") + start;
    assert_eq!(
        &readme[start..stop],
        parameter_table::markdown(),
        "regenerate with `gearscope parameters --markdown`"
    );
}

#[test]
fn overrides_name_the_key_and_are_validated_with_the_file() {
    let p = config::apply_overrides(
        &Params::default(),
        &[
            "mesh.friction_coefficient=0.1".into(),
            "material.plane_model=plane_stress".into(),
        ],
    )
    .unwrap();
    assert_eq!(p.mesh.friction_coefficient, 0.1);
    assert_eq!(
        p.material.plane_model,
        gearscope::params::PlaneModel::PlaneStress
    );
    let err = config::apply_overrides(
        &Params::default(),
        &[
            "pinion.teeth=2".into(),
            "nokey=1".into(),
            "mesh.damping_n_s_per_m=x".into(),
        ],
    )
    .unwrap_err();
    let fields: Vec<&str> = err.fields().iter().map(|f| f.field.as_str()).collect();
    assert_eq!(fields.len(), 3, "{err}");
    assert!(fields.contains(&"pinion.teeth"), "{fields:?}");
    assert!(fields.iter().any(|f| f.contains("nokey")), "{fields:?}");
    assert!(err.is_bad_input());
}

#[test]
fn every_preset_file_parses_and_the_modification_presets_modify() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/presets");
    for name in [
        "paper_tip_relief.toml",
        "paper_pitch_error_eccentricity.toml",
    ] {
        let p = config::load(&dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e:?}"));
        assert!(
            !(p.pinion.modification.is_none() && p.gear.modification.is_none()),
            "{name}"
        );
    }
}

#[test]
fn bad_modification_input_is_refused_naming_each_key_and_its_range() {
    let dir = tempfile::tempdir().unwrap();
    let unsorted = dir.path().join("unsorted.csv");
    std::fs::write(&unsorted, "roll_length_mm,deviation_um\n10,1\n9,2\n").unwrap();
    let text = format!(
        "[pinion.modification]\ntip_relief_um = -5\npitch_deviations_um = [1, 2]\n\
         flank_offsets_um = [inf]\n[gear.modification]\nprofile_deviation_csv = {:?}\n\
         eccentricity_um = nan\n",
        unsorted.display().to_string()
    );
    let err = config::parse(&text).unwrap_err();
    assert!(err.is_bad_input());
    let fields: Vec<&str> = err.fields().iter().map(|f| f.field.as_str()).collect();
    for key in [
        "pinion.modification.tip_relief_um",
        "pinion.modification.pitch_deviations_um",
        "pinion.modification.flank_offsets_um",
        "gear.modification.profile_deviation_csv",
        "gear.modification.eccentricity_um",
    ] {
        assert!(fields.contains(&key), "{key} not in {fields:?}");
    }
    let csv = err
        .fields()
        .into_iter()
        .find(|f| f.field == "gear.modification.profile_deviation_csv")
        .unwrap();
    assert!(csv.allowed.contains("strictly increasing"), "{csv:?}");
    // A relief longer than the active profile, alone: the derived end names its reason.
    let err = config::parse(
        "[pinion.modification]\ntip_relief_um = 20\ntip_relief_roll_length_mm = 40\n",
    )
    .unwrap_err();
    let f = &err.fields()[0];
    assert_eq!(f.field, "pinion.modification.tip_relief_roll_length_mm");
    assert!(f.allowed.contains("active profile"), "{f:?}");
}
