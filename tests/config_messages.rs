//! What a bad parameter set is told: unknown keys and sections named as such with the nearest
//! known one, every bad field of a set at once (the geometry-dependent checks included, where
//! the fields they follow from are valid), `--set` values on one line, echoed text of bounded
//! length, ranges that are never NaN nor empty, whole numbers written as such, values echoed as
//! the user wrote them, and a bounded `--pinion-angle`.

use gearscope::config::parameter_table::{self, Kind, Limit, PARAMETERS};
use gearscope::config::{self};
use gearscope::Params;

/// The error text of a configuration file, or a panic when it is accepted.
fn refused(text: &str) -> String {
    match config::parse(text) {
        Ok(_) => panic!("accepted: {text}"),
        Err(e) => {
            assert!(e.is_bad_input(), "{e:?}");
            e.report()
        }
    }
}

/// The error text of `--set` overrides on the paper's set, or a panic when they are accepted.
fn refused_set(overrides: &[&str]) -> gearscope::Error {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    match config::apply_overrides(&Params::default(), &overrides) {
        Ok(_) => panic!("accepted: {overrides:?}"),
        Err(e) => {
            assert!(e.is_bad_input(), "{e:?}");
            e
        }
    }
}

fn fields_of(e: &gearscope::Error) -> Vec<String> {
    e.fields().iter().map(|f| f.field.clone()).collect()
}

fn gearscope(args: &[&str]) -> (Option<i32>, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(args)
        .output()
        .expect("run gearscope");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn an_unknown_key_is_called_unknown_with_its_sections_keys_and_the_nearest_key() {
    let msg = refused("[geometry]\nslices = 3\n");
    assert!(
        msg.starts_with("geometry.slices: unknown key; [geometry] has the keys module_mm, "),
        "{msg}"
    );
    assert!(!msg.contains("out of range"), "{msg}");
    let msg = refused("[mesh]\nfriction = 0.1\n");
    assert!(
        msg.contains("did you mean `mesh.friction_coefficient`?"),
        "{msg}"
    );
    // A key of another section, and a key of a sub-table with a typo.
    let msg = refused("[geometry]\nteeth = 20\n");
    assert!(msg.contains("did you mean `pinion.teeth`?"), "{msg}");
    let msg = refused("[pinion.modification]\ntip_releif_um = 5\n");
    assert!(
        msg.contains("did you mean `pinion.modification.tip_relief_um`?"),
        "{msg}"
    );
    // Nothing near: no suggestion.
    let msg = refused("[mesh]\nzzzzqqq = 1\n");
    assert!(!msg.contains("did you mean"), "{msg}");
}

#[test]
fn an_unknown_section_is_called_unknown_with_the_sections_and_the_nearest_one() {
    let msg = refused("[pinon]\nteeth = 20\n");
    assert!(msg.contains("[pinon]: unknown section; "), "{msg}");
    assert!(msg.contains("[geometry], [pinion], [gear]"), "{msg}");
    assert!(msg.contains("did you mean `[pinion]`?"), "{msg}");
    assert!(!msg.contains("out of range"), "{msg}");
}

#[test]
fn an_unknown_set_key_or_section_is_called_unknown_with_the_nearest_key() {
    let e = refused_set(&["mesh.friction=0.1"]);
    let msg = e.to_string();
    assert!(
        msg.starts_with("--set mesh.friction: unknown key; [mesh] has the keys damping_n_s_per_m, friction_coefficient"),
        "{msg}"
    );
    assert!(
        msg.contains("did you mean `mesh.friction_coefficient`?"),
        "{msg}"
    );
    let msg = refused_set(&["pinon.teeth=20"]).to_string();
    assert!(msg.contains("unknown section"), "{msg}");
    assert!(msg.contains("did you mean `pinion.teeth`?"), "{msg}");
    let msg = refused_set(&["teeth=20"]).to_string();
    assert!(msg.contains("did you mean `pinion.teeth`?"), "{msg}");
    assert!(!msg.contains("out of range"), "{msg}");
}

#[test]
fn every_bad_field_of_a_set_is_reported_with_the_geometry_dependent_ones() {
    // The tester's case: a relief longer than the active profile beside a friction of 2.
    let e = refused_set(&[
        "pinion.modification.tip_relief_roll_length_mm=30",
        "mesh.friction_coefficient=2",
    ]);
    let fields = fields_of(&e);
    assert!(
        fields.contains(&"pinion.modification.tip_relief_roll_length_mm".to_string()),
        "{fields:?}"
    );
    assert!(
        fields.contains(&"mesh.friction_coefficient".to_string()),
        "{fields:?}"
    );
    // The pair's feasibility checks (undercut, rim) beside an unknown key and a bad friction,
    // in a file.
    let msg = refused(
        "[pinion]\nteeth = 18\n[gear]\nshaft_radius_mm = 45\n[mesh]\nfriction_coefficient = 2\nfrction = 1\n",
    );
    for key in [
        "pinion.teeth",
        "gear.shaft_radius_mm",
        "mesh.friction_coefficient",
        "mesh.frction",
    ] {
        assert!(msg.contains(key), "{key} missing: {msg}");
    }
    // A derived bound is not checked when the field it follows from is itself bad: one bad
    // module is reported once.
    let e = refused_set(&["geometry.module_mm=-1", "geometry.normal_backlash_mm=0.2"]);
    assert_eq!(fields_of(&e), vec!["geometry.module_mm".to_string()]);
}

#[test]
fn each_derived_bound_is_checked_beside_a_bad_field_it_does_not_follow_from() {
    // Generated from the table: every field with a derived upper end, set just above it, beside
    // each fixed-range field set out of range, reports both.
    let p = Params::default();
    let mut checked = 0;
    let mut failures = Vec::new();
    let derived: Vec<_> = PARAMETERS
        .iter()
        .filter(|s| matches!(s.max.limit, Limit::Derived(..)))
        .collect();
    let fixed_bad = [
        "mesh.friction_coefficient=2",
        "material.poisson_ratio=0.7",
        "drive.brake_torque_n_m=0",
        "rating.accuracy_grade=40",
        "rating.application_factor=9",
    ];
    for spec in &derived {
        let hi = spec.max.value(&p).expect("evaluates on the paper's set");
        let over = format!("{}={}", spec.key, hi * 1.01 + 1e-3);
        for other in fixed_bad {
            let overrides = [over.clone(), other.to_string()];
            let fields = match config::apply_overrides(&p, &overrides) {
                Ok(_) => {
                    failures.push(format!("{overrides:?}: accepted"));
                    continue;
                }
                Err(e) => fields_of(&e),
            };
            let other_key = other.split_once('=').unwrap().0;
            if !(fields.iter().any(|f| f == spec.key) && fields.iter().any(|f| f == other_key)) {
                failures.push(format!("{overrides:?}: reported only {fields:?}"));
            }
            checked += 1;
        }
    }
    assert!(checked >= 5 * 5, "{checked}");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn a_set_value_with_a_newline_or_any_control_character_is_refused() {
    let e = refused_set(&["pinion.teeth=20\n[mesh]\nfriction_coefficient=5"]);
    let msg = e.to_string();
    assert!(msg.contains("--set"), "{msg}");
    assert!(!msg.contains('\n'), "the echo is on one line: {msg}");
    assert!(msg.contains("control character"), "{msg}");
    // Every control character, anywhere in an otherwise valid override.
    let good = "mesh.friction_coefficient=0.1";
    let controls = (0u32..0x20).chain(0x7f..0xa0).filter_map(char::from_u32);
    let mut failures = Vec::new();
    for c in controls {
        for at in [0, 9, 26, good.len()] {
            let mut text = good.to_string();
            text.insert(at, c);
            match config::apply_overrides(&Params::default(), &[text.clone()]) {
                Ok(_) => failures.push(format!("{text:?}: accepted")),
                Err(e) if e.to_string().chars().any(char::is_control) => {
                    failures.push(format!("{text:?}: echoed raw: {e}"))
                }
                Err(_) => {}
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn echoed_keys_and_values_are_shortened_with_an_ellipsis() {
    let long = "x".repeat(3 << 20);
    let mut failures = Vec::new();
    for len in [61, 100, 10_000, long.len()] {
        let name = &long[..len];
        let texts = [
            config::parse(&format!("[geometry]\n{name} = 1\n")).map(|_| ()),
            config::parse(&format!("[{name}]\nteeth = 1\n")).map(|_| ()),
            config::apply_overrides(&Params::default(), &[format!("{name}=1")]).map(|_| ()),
            config::apply_overrides(&Params::default(), &[format!("mesh.{name}=1")]).map(|_| ()),
            config::apply_overrides(
                &Params::default(),
                &[format!("mesh.friction_coefficient={name}")],
            )
            .map(|_| ()),
            config::apply_overrides(&Params::default(), &[name.to_string()]).map(|_| ()),
        ];
        for (i, t) in texts.into_iter().enumerate() {
            match t {
                Ok(()) => failures.push(format!("case {i}, {len} chars: accepted")),
                Err(e) => {
                    let msg = e.report();
                    if msg.len() > 2000 || !msg.contains('…') {
                        failures.push(format!("case {i}, {len} chars: {} bytes", msg.len()));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // Through the binary: a 100 kB key (near the longest argument the system passes) gives a
    // short message.
    let (code, stderr) = gearscope(&["geometry", "--set", &format!("{}=1", &long[..100_000])]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(stderr.len() < 2000, "{} bytes of stderr", stderr.len());
}

/// Every interval `[a, b]`, `(a, b]`, … in `text` with numeric ends.
fn intervals(text: &str) -> Vec<(bool, f64, f64, bool)> {
    let mut out = Vec::new();
    for (i, open) in text.char_indices().filter(|(_, c)| *c == '[' || *c == '(') {
        let rest = &text[i + 1..];
        let Some(end) = rest.find([']', ')']) else {
            continue;
        };
        let inner = &rest[..end];
        let Some((a, b)) = inner.split_once(", ") else {
            continue;
        };
        let b = b.split(" (").next().unwrap_or(b);
        if let (Ok(a), Ok(b)) = (a.trim().parse::<f64>(), b.trim().parse::<f64>()) {
            let close = rest.as_bytes()[end] == b')';
            out.push((open == '(', a, b, close));
        }
    }
    out
}

#[test]
fn no_range_in_a_message_is_nan_infinite_or_empty() {
    // A grid over the fields the derived bounds and the pair's checks follow from; every range a
    // refusal prints is a real, non-empty interval.
    let mut failures = Vec::new();
    let mut cases = 0;
    for module in ["1e-320", "1e-300", "1e-9", "5", "999"] {
        for teeth in ["6", "12", "20"] {
            for shift in ["-1", "0", "1.5"] {
                for dedendum in ["1.25", "2"] {
                    let text = format!(
                        "[geometry]\nmodule_mm = {module}\nrack_dedendum_factor = {dedendum}\n\
                         [pinion]\nteeth = {teeth}\nprofile_shift = {shift}\n\
                         [pinion.modification]\ntip_relief_um = 10\ntip_relief_roll_length_mm = 2\n"
                    );
                    cases += 1;
                    let Err(e) = config::parse(&text) else {
                        continue;
                    };
                    let msg = e.report();
                    if msg.contains("NaN") || msg.contains("inf") {
                        failures.push(format!("{text}\n→ {msg}"));
                    }
                    for (lo_open, lo, hi, hi_open) in intervals(&msg) {
                        let empty = lo > hi || (lo == hi && (lo_open || hi_open));
                        if empty || !lo.is_finite() || !hi.is_finite() {
                            failures.push(format!("{text}\n→ empty range in {msg}"));
                        }
                    }
                }
            }
        }
    }
    assert_eq!(cases, 5 * 3 * 3 * 2);
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn a_tiny_module_prints_no_nan() {
    let msg = refused("[geometry]\nmodule_mm = 1e-320\n");
    assert!(!msg.contains("NaN"), "{msg}");
    // Every table range, on every module from 1e-323 mm to its maximum.
    for exp in -323..=3 {
        let mut p = Params::default();
        p.geometry.module = 10f64.powi(exp) * 1e-3;
        for spec in &PARAMETERS {
            let allowed = spec.allowed(&p);
            assert!(
                !allowed.contains("NaN"),
                "module 1e{exp}: {}: {allowed}",
                spec.key
            );
        }
    }
}

#[test]
fn a_bound_that_leaves_no_value_says_so_and_names_its_causes() {
    // A pointed pinion tip (profile shift 1.5): no tip rounding fits it at all.
    let msg = refused("[pinion]\nprofile_shift = 1.5\n");
    assert!(msg.contains("geometry.tip_rounding_radius_mm"), "{msg}");
    assert!(!msg.contains("(0, 0"), "{msg}");
    assert!(msg.contains("no value is admissible"), "{msg}");
    assert!(msg.contains("pinion.profile_shift"), "{msg}");
    // A pinion too small for any shaft (root radius less one module below 0).
    let msg = refused(
        "[geometry]\nrack_dedendum_factor = 2\nrack_root_radius_factor = 0\n[pinion]\nteeth = 6\n",
    );
    assert!(msg.contains("pinion.shaft_radius_mm"), "{msg}");
    assert!(!msg.contains("(0, -"), "{msg}");
    assert!(msg.contains("pinion.teeth"), "{msg}");
}

#[test]
fn a_whole_number_written_with_a_point_or_exponent_is_told_how_to_write_it() {
    let msg = refused_set(&["pinion.teeth=2e1"]).to_string();
    assert!(
        msg.contains("pinion.teeth = 2e1 must be written as a whole number"),
        "{msg}"
    );
    assert!(msg.contains("e.g. 20"), "{msg}");
    assert!(!msg.contains("out of range"), "{msg}");
    let msg = refused("[gear]\nteeth = 20.0\n");
    assert!(msg.contains("must be written as a whole number"), "{msg}");
    assert!(msg.contains("e.g. 20"), "{msg}");
    // Not whole at all: an example from the range.
    let msg = refused_set(&["rating.accuracy_grade=6.5"]).to_string();
    assert!(msg.contains("must be written as a whole number"), "{msg}");
}

#[test]
fn a_value_is_echoed_as_the_user_wrote_it() {
    let msg = refused_set(&["pinion.modification.tip_relief_um=1001"]).to_string();
    assert!(
        msg.contains("pinion.modification.tip_relief_um = 1001 is out of range"),
        "{msg}"
    );
    let msg = refused("[gear.modification]\neccentricity_um = 1001\n");
    assert!(
        msg.contains("gear.modification.eccentricity_um = 1001 is out of range"),
        "{msg}"
    );
    // Without the text as written (the explorer's check of a value): sensible digits.
    let spec = parameter_table::spec("pinion.modification.tip_relief_um").unwrap();
    let mut p = Params::default();
    spec.set_shown(&mut p, 1001.0);
    let e = spec.check(&p).expect("out of range");
    assert_eq!(e.value, "1001");
    // Every micrometre and millimetre key, a value just past its fixed upper end written with
    // few digits, is echoed as written.
    let mut failures = Vec::new();
    for spec in PARAMETERS.iter().filter(|s| {
        matches!(s.kind, Kind::Real) && matches!(s.max.limit, Limit::Fixed(_)) && !s.max.open
    }) {
        let Limit::Fixed(hi) = spec.max.limit else {
            unreachable!()
        };
        let written = gearscope::config::limits::fmt_number(hi * 1.001);
        let set = format!("{}={written}", spec.key);
        match config::apply_overrides(&Params::default(), std::slice::from_ref(&set)) {
            Ok(_) => failures.push(format!("{set}: accepted")),
            Err(e) => {
                let msg = e.to_string();
                if !msg.contains(&format!("{} = {written} ", spec.key)) {
                    failures.push(format!("{set}: {msg}"));
                }
                let mut p = Params::default();
                spec.set_shown(&mut p, hi * 1.001);
                let shown = spec.check(&p).map(|e| e.value).unwrap_or_default();
                if shown.len() > 12 {
                    failures.push(format!("{}: shown as {shown}", spec.key));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn a_pinion_angle_past_its_bound_is_refused_naming_the_flag_and_range() {
    for angle in ["1e308", "-1e308", "1e7"] {
        let (code, stderr) = gearscope(&["contact", "--pinion-angle", angle]);
        assert_eq!(code, Some(2), "{angle}: {stderr}");
        assert!(stderr.contains("--pinion-angle"), "{stderr}");
        assert!(stderr.contains("is out of range: ["), "{stderr}");
    }
    let (code, stderr) = gearscope(&["contact", "--pinion-angle", "720"]);
    assert_eq!(code, Some(0), "{stderr}");
}
