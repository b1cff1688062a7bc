//! The parameters two results carry, flattened to `section.key` and compared.

use std::collections::BTreeMap;

/// Keys that fix the gear set: the numbers of teeth and the module. Two results that differ in
/// any of them are not comparable (their mesh periods at one speed and their tooth pairs do not
/// correspond); every other parameter may differ with `--allow-different-config`.
pub const GEAR_SET_KEYS: [&str; 3] = ["pinion.teeth", "gear.teeth", "geometry.module_mm"];

/// One parameter that differs (`None`: absent on that side).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ParamDiff {
    pub key: String,
    pub baseline: Option<String>,
    pub current: Option<String>,
    /// One of [`GEAR_SET_KEYS`].
    pub gear_set: bool,
}

/// Flattens a TOML document into `section.key` → value (as TOML writes it).
pub fn flatten_toml(text: &str) -> Result<BTreeMap<String, String>, String> {
    let table: toml::Table = toml::from_str(text).map_err(|e| format!("parameters: {e}"))?;
    let mut out = BTreeMap::new();
    flatten("", &table, &mut out);
    Ok(out)
}

fn flatten(prefix: &str, table: &toml::Table, out: &mut BTreeMap<String, String>) {
    for (k, v) in table {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(t) => flatten(&key, t, out),
            v => {
                out.insert(key, v.to_string());
            }
        }
    }
}

/// The keys whose values differ (or that only one side has), gear-set keys first.
pub fn differences(b: &BTreeMap<String, String>, c: &BTreeMap<String, String>) -> Vec<ParamDiff> {
    let mut keys: Vec<&String> = b.keys().chain(c.keys()).collect();
    keys.sort();
    keys.dedup();
    let mut out: Vec<ParamDiff> = keys
        .into_iter()
        .filter(|k| b.get(*k) != c.get(*k))
        .map(|k| ParamDiff {
            key: k.clone(),
            baseline: b.get(k).cloned(),
            current: c.get(k).cloned(),
            gear_set: GEAR_SET_KEYS.contains(&k.as_str()),
        })
        .collect();
    out.sort_by_key(|d| !d.gear_set);
    out
}

/// `key: baseline → current`.
pub fn describe(d: &ParamDiff) -> String {
    let side = |v: &Option<String>| v.clone().unwrap_or_else(|| "(absent)".to_string());
    format!("{}: {} → {}", d.key, side(&d.baseline), side(&d.current))
}

/// An error for a different gear set, or for other differences unless `allow`.
pub fn check(diffs: &[ParamDiff], allow: bool) -> Result<(), String> {
    let list = |ds: &[&ParamDiff]| {
        ds.iter()
            .map(|d| describe(d))
            .collect::<Vec<_>>()
            .join("; ")
    };
    let gear_set: Vec<&ParamDiff> = diffs.iter().filter(|d| d.gear_set).collect();
    if !gear_set.is_empty() {
        return Err(format!(
            "a different gear set ({}): the results are not comparable",
            list(&gear_set)
        ));
    }
    if !allow && !diffs.is_empty() {
        let all: Vec<&ParamDiff> = diffs.iter().collect();
        return Err(format!(
            "the parameters differ ({}); pass --allow-different-config to compare anyway",
            list(&all)
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_changed_friction_coefficient_is_named_and_allowed_on_request() {
        let b = flatten_toml("[mesh]\nfriction_coefficient = 0.05\n[pinion]\nteeth = 20\n")
            .expect("toml");
        let c = flatten_toml("[mesh]\nfriction_coefficient = 0.06\n[pinion]\nteeth = 20\n")
            .expect("toml");
        let d = differences(&b, &c);
        assert_eq!(d.len(), 1);
        assert_eq!(describe(&d[0]), "mesh.friction_coefficient: 0.05 → 0.06");
        assert!(check(&d, false).is_err());
        assert!(check(&d, true).is_ok());
    }

    #[test]
    fn a_different_gear_set_is_refused_even_when_differences_are_allowed() {
        let b = flatten_toml("[pinion]\nteeth = 20\n").expect("toml");
        let c = flatten_toml("[pinion]\nteeth = 21\n").expect("toml");
        let e = check(&differences(&b, &c), true).expect_err("gear set");
        assert!(e.contains("pinion.teeth: 20 → 21"), "{e}");
    }
}
