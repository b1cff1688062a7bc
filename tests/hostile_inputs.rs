//! Property tests: random and mutated configuration files and `--set` flags never panic, and
//! every rejection is bad input (exit code 2) that names the fields at fault.
//!
//! The config cases run in-process (10 000 of them, a few seconds); the flag cases run the
//! binary, so there are fewer of them (each is a process start).

use gearscope::config::parameter_table::{self, PARAMETERS};
use gearscope::config::{self, PAPER_PRESET_TOML};
use proptest::prelude::*;

/// Values a hostile user might write after `key =`.
fn hostile_value() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|v| format!("{v:?}")),
        any::<i64>().prop_map(|v| v.to_string()),
        (-1e3..1e3f64).prop_map(|v| format!("{v:?}")),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("1e308".to_string()),
        Just("-0.0".to_string()),
        Just("\"plane_stress\"".to_string()),
        Just("\"\"".to_string()),
        Just("[1, 2]".to_string()),
        Just("{ a = 1 }".to_string()),
        Just("true".to_string()),
        "[a-z0-9 ._\"=\\[\\]-]{0,12}",
    ]
}

/// A table key (`section.name`) names a real parameter or section, or the pair's contact ratio.
fn names_a_known_field(field: &str) -> bool {
    parameter_table::spec(field).is_some()
        || PARAMETERS.iter().any(|s| s.name() == field)
        || parameter_table::Section::ALL
            .iter()
            .any(|s| field == s.name() || field.starts_with(&format!("{}.", s.name())))
        || field.starts_with("geometry (")
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 10_000,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn a_mutated_preset_is_either_valid_or_refused_naming_its_fields(
        line in 0usize..64,
        value in hostile_value(),
        drop_line in any::<bool>(),
        extra in proptest::option::of("[a-z_]{1,10} = [0-9]{1,3}"),
    ) {
        let lines: Vec<&str> = PAPER_PRESET_TOML.lines().collect();
        let i = line % lines.len();
        let mut mutated_key = None;
        let mut out = Vec::new();
        let mut section = "";
        for (j, l) in lines.iter().enumerate() {
            if l.starts_with('[') {
                section = l.trim_start_matches('[').split(']').next().unwrap_or("");
            }
            if j == i {
                if drop_line {
                    continue;
                }
                if let Some((k, _)) = l.split_once('=') {
                    mutated_key = Some(format!("{section}.{}", k.trim()));
                    out.push(format!("{} = {value}", k.trim()));
                    continue;
                }
            }
            out.push((*l).to_string());
        }
        if let Some(e) = &extra {
            out.push(e.clone());
        }
        let text = out.join("\n");
        match config::parse(&text) {
            Ok(p) => {
                // Accepted: then it is valid, and every field is finite.
                prop_assert!(config::validate(&p).is_ok());
                for s in &PARAMETERS {
                    prop_assert!((s.get)(&p).is_finite(), "{} not finite", s.key);
                }
            }
            Err(e) => {
                prop_assert!(e.is_bad_input(), "{e:?}");
                if !matches!(e, gearscope::Error::ConfigSyntax { .. }) {
                    prop_assert!(!e.fields().is_empty(), "{e:?}");
                    for f in e.fields() {
                        prop_assert!(names_a_known_field(&f.field), "unknown field name {}", f.field);
                        prop_assert!(!f.allowed.is_empty());
                    }
                    // A number outside a fixed range is refused under its own key.
                    if let (Some(key), Ok(v)) = (&mutated_key, value.parse::<f64>()) {
                        if let Some(spec) = parameter_table::spec(key) {
                            let fixed = matches!(spec.min.limit, parameter_table::Limit::Fixed(_))
                                && matches!(spec.max.limit, parameter_table::Limit::Fixed(_));
                            if fixed && !spec.accepts(&gearscope::Params::default(), v) {
                                prop_assert!(
                                    e.fields().iter().any(|f| &f.field == key),
                                    "{key} = {value} refused without naming it: {e}"
                                );
                            }
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn arbitrary_text_never_panics_the_parser(text in "\\PC{0,200}") {
        if let Err(e) = config::parse(&text) {
            prop_assert!(e.is_bad_input());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 96,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn a_hostile_set_flag_exits_0_or_2_naming_the_key(
        spec_index in 0usize..PARAMETERS.len(),
        value in hostile_value(),
    ) {
        let key = PARAMETERS[spec_index].key;
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_gearscope"))
            .args(["geometry", "--json", "--set", &format!("{key}={value}")])
            .output()
            .expect("run gearscope");
        let code = out.status.code();
        let stderr = String::from_utf8_lossy(&out.stderr);
        prop_assert!(code == Some(0) || code == Some(2), "exit {code:?}: {stderr}");
        prop_assert!(!stderr.contains("panicked"), "{stderr}");
        if code == Some(2) {
            prop_assert!(stderr.contains("gearscope:"), "{stderr}");
            prop_assert!(
                stderr.contains(key) || stderr.contains("geometry") || stderr.contains("teeth"),
                "{key}={value}: {stderr}"
            );
        }
    }
}
