//! The CSV and JSON files of `gearscope run`, `sweep` and `static`, read into a [`Dataset`].
//!
//! The kind is told by the columns (CSV header) or keys (JSON) each subcommand writes; a file of
//! another kind is refused with what was expected. CSV files carry no parameters; JSON files carry
//! their top-level settings (speed, μ, bearings, model), compared as parameters.

use super::{Axis, Dataset, Format, Kind, RunAxis, Scalar, Signal, TOOTH_FORCE};
use serde_json::Value;
use std::collections::BTreeMap;

/// (column / JSON key, signal name, unit) of one kind's signals.
type Columns = &'static [(&'static str, &'static str, &'static str)];

const RUN_COLUMNS: Columns = &[
    ("transmission_error_m", "transmission_error", "m"),
    (
        "pinion_bearing_force_normal_n",
        "bearing_force/pinion/normal",
        "N",
    ),
    (
        "pinion_bearing_force_frictional_n",
        "bearing_force/pinion/frictional",
        "N",
    ),
    (
        "gear_bearing_force_normal_n",
        "bearing_force/gear/normal",
        "N",
    ),
    (
        "gear_bearing_force_frictional_n",
        "bearing_force/gear/frictional",
        "N",
    ),
];

const STATIC_COLUMNS: Columns = &[
    ("bearing_force_normal_n", "bearing_force/pinion/normal", "N"),
    (
        "bearing_force_frictional_n",
        "bearing_force/pinion/frictional",
        "N",
    ),
    ("pinion_torque_n_m", "pinion_torque", "N m"),
    ("transmission_error_m", "transmission_error", "m"),
    ("mesh_stiffness_n_per_m", "mesh_stiffness", "N/m"),
];

const SWEEP_COLUMNS: Columns = &[
    ("pinion_normal_pp_n", "peak_to_peak/pinion_normal", "N"),
    (
        "pinion_frictional_pp_n",
        "peak_to_peak/pinion_frictional",
        "N",
    ),
    ("gear_normal_pp_n", "peak_to_peak/gear_normal", "N"),
    ("gear_frictional_pp_n", "peak_to_peak/gear_frictional", "N"),
    ("max_tooth_force_n", "peak_to_peak/max_tooth_force", "N"),
    ("contact_loss_fraction", "contact_loss_fraction", "1"),
    (
        "min_back_flank_clearance_m",
        "min_back_flank_clearance",
        "m",
    ),
];

/// Top-level JSON keys compared as parameters.
const JSON_PARAMETERS: [&str; 4] = ["rpm", "friction_coefficient", "stiff_bearings", "model"];

/// The rows of a table, whatever the format.
struct Rows {
    kind: Kind,
    format: Format,
    axis: Axis,
    /// Name of the abscissa column.
    x_column: &'static str,
    x: Vec<f64>,
    columns: Columns,
    /// Per column of `columns`, its values.
    values: Vec<Vec<f64>>,
    /// Per row, (pinion tooth, force [N]) of each contact.
    contacts: Vec<Vec<(i64, f64)>>,
}

impl Rows {
    fn new(kind: Kind, format: Format, axis: Axis, x_column: &'static str) -> Self {
        let columns = match kind {
            Kind::Run => RUN_COLUMNS,
            Kind::Static => STATIC_COLUMNS,
            Kind::Sweep => SWEEP_COLUMNS,
        };
        Self {
            kind,
            format,
            axis,
            x_column,
            x: Vec::new(),
            columns,
            values: vec![Vec::new(); columns.len()],
            contacts: Vec::new(),
        }
    }

    /// Into signals: one per column, and one per pinion tooth (0 where it carries no force).
    fn into_dataset(self, parameters: Option<BTreeMap<String, String>>) -> Result<Dataset, String> {
        if self.x.is_empty() {
            return Err("no rows".to_string());
        }
        if let Some(i) = (1..self.x.len())
            .find(|&i| self.x[i].partial_cmp(&self.x[i - 1]) != Some(std::cmp::Ordering::Greater))
        {
            return Err(format!(
                "`{}` does not increase at row {} ({} after {}){}",
                self.x_column,
                i + 1,
                self.x[i],
                self.x[i - 1],
                if self.axis == Axis::PinionAngle && self.kind == Kind::Run {
                    ": compare on time (--axis time)"
                } else {
                    ""
                }
            ));
        }
        let mut signals: Vec<Signal> = self
            .columns
            .iter()
            .zip(self.values)
            .map(|(&(col, name, unit), y)| Signal {
                name: name.to_string(),
                source: col.to_string(),
                unit,
                x: self.x.clone(),
                y,
                zero_outside: false,
            })
            .collect();
        let mut teeth: BTreeMap<i64, Vec<f64>> = BTreeMap::new();
        for (row, contacts) in self.contacts.iter().enumerate() {
            for &(tooth, force) in contacts {
                teeth
                    .entry(tooth)
                    .or_insert_with(|| vec![0.0; self.x.len()])[row] += force;
            }
        }
        for (tooth, y) in teeth {
            signals.push(Signal {
                name: format!("{TOOTH_FORCE}p{tooth}"),
                source: format!("pinion tooth {tooth}"),
                unit: "N",
                x: self.x.clone(),
                y,
                zero_outside: false,
            });
        }
        Ok(Dataset {
            kind: self.kind,
            format: self.format,
            axis: self.axis,
            parameters,
            signals,
            scalars: Vec::new(),
            notes: Vec::new(),
        })
    }
}

/// The abscissa column of a run for the chosen axis.
fn run_x(run_axis: RunAxis) -> (Axis, &'static str) {
    match run_axis {
        RunAxis::Time => (Axis::Time, "time_s"),
        RunAxis::PinionAngle => (Axis::PinionAngle, "pinion_angle_deg"),
    }
}

/// Reads a `run`, `sweep` or `static` CSV file.
pub fn read_csv(text: &str, run_axis: RunAxis) -> Result<Dataset, String> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(text.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| format!("CSV header: {e}"))?
        .iter()
        .map(str::to_string)
        .collect();
    let has = |c: &str| header.iter().any(|h| h == c);
    let mut rows = if has("time_s") && has("pinion_bearing_force_normal_n") {
        let (axis, x) = run_x(run_axis);
        Rows::new(Kind::Run, Format::Csv, axis, x)
    } else if has("rpm") && has("pinion_normal_pp_n") {
        Rows::new(Kind::Sweep, Format::Csv, Axis::Rpm, "rpm")
    } else if has("pinion_angle_deg") && has("bearing_force_normal_n") {
        Rows::new(
            Kind::Static,
            Format::Csv,
            Axis::PinionAngle,
            "pinion_angle_deg",
        )
    } else {
        return Err(format!(
            "not a CSV of `gearscope run`, `sweep` or `static` (its header begins `{}`; expected \
             `time_s,…` with bearing forces, `rpm,pinion_normal_pp_n,…` or \
             `pinion_angle_deg,…,bearing_force_normal_n,…`)",
            header.iter().take(3).cloned().collect::<Vec<_>>().join(",")
        ));
    };
    let index = |c: &str| {
        header
            .iter()
            .position(|h| h == c)
            .ok_or_else(|| format!("CSV column `{c}` missing"))
    };
    let x_index = index(rows.x_column)?;
    let value_index: Vec<usize> = rows
        .columns
        .iter()
        .map(|(c, _, _)| index(c))
        .collect::<Result<_, _>>()?;
    // Contact slots c{i}_pinion_tooth / c{i}_force_n (run and static).
    let mut slots = Vec::new();
    while let (Ok(t), Ok(f)) = (
        index(&format!("c{}_pinion_tooth", slots.len())),
        index(&format!("c{}_force_n", slots.len())),
    ) {
        slots.push((t, f));
    }
    for (n, record) in reader.records().enumerate() {
        let record = record.map_err(|e| format!("CSV: {e}"))?;
        let line = || record.position().map_or(n as u64 + 2, |p| p.line());
        let field = |i: usize| record.get(i).unwrap_or("");
        let number = |i: usize| -> Result<f64, String> {
            let text = field(i).trim();
            let why = match text.parse::<f64>() {
                Ok(v) if v.is_finite() => return Ok(v),
                // An infinite baseline makes every tolerance infinite; a NaN compares with
                // nothing: neither is a result to gate on.
                Ok(_) => "is not a finite number",
                Err(_) => "is not a number",
            };
            Err(format!(
                "line {}, column `{}`: `{}` {why}",
                line(),
                header[i],
                field(i)
            ))
        };
        rows.x.push(number(x_index)?);
        for (k, &i) in value_index.iter().enumerate() {
            rows.values[k].push(number(i)?);
        }
        let mut contacts = Vec::new();
        for &(t, f) in &slots {
            if field(t).trim().is_empty() {
                continue;
            }
            let tooth = field(t).trim().parse::<i64>().map_err(|_| {
                format!(
                    "line {}, column `{}`: `{}` is not a tooth index",
                    line(),
                    header[t],
                    field(t)
                )
            })?;
            contacts.push((tooth, number(f)?));
        }
        rows.contacts.push(contacts);
    }
    rows.into_dataset(None)
}

fn get_f64(v: &Value, key: &str, at: &str) -> Result<f64, String> {
    v.get(key)
        .and_then(Value::as_f64)
        .ok_or_else(|| format!("{at}: key `{key}` missing or not a number"))
}

/// Reads the JSON printed by `gearscope run --json`, `sweep --json` or `static --json`.
pub fn read_json(text: &str, run_axis: RunAxis) -> Result<Dataset, String> {
    let root: Value = serde_json::from_str(text).map_err(|e| format!("JSON: {e}"))?;
    let (mut rows, items, contacts_key) = json_layout(&root, run_axis)?;
    let list = root
        .get(items)
        .and_then(Value::as_array)
        .ok_or_else(|| format!("`{items}` is not a list"))?;
    for (n, item) in list.iter().enumerate() {
        let at = format!("{items}[{n}]");
        rows.x.push(get_f64(item, rows.x_column, &at)?);
        for (k, (key, _, _)) in rows.columns.iter().enumerate() {
            rows.values[k].push(get_f64(item, key, &at)?);
        }
        let mut contacts = Vec::new();
        if let Some(key) = contacts_key {
            json_contacts(item, key, &at, &mut contacts)?;
        }
        rows.contacts.push(contacts);
    }
    let parameters: BTreeMap<String, String> = JSON_PARAMETERS
        .iter()
        .filter_map(|k| Some((k.to_string(), root.get(*k)?.to_string())))
        .collect();
    let kind = rows.kind;
    let mut data = rows.into_dataset(Some(parameters))?;
    match kind {
        Kind::Run => run_json_scalars(&root, &mut data)?,
        Kind::Sweep => sweep_json_scalars(&root, &mut data)?,
        Kind::Static => {}
    }
    Ok(data)
}

/// Which result the JSON `root` is, by its keys: its empty rows, the key of its list of rows and
/// the key of each row's contacts (if any).
fn json_layout(
    root: &Value,
    run_axis: RunAxis,
) -> Result<(Rows, &'static str, Option<&'static str>), String> {
    let has = |k: &str| root.get(k).is_some();
    if has("samples") && has("peak_to_peak") {
        let (axis, x) = run_x(run_axis);
        Ok((
            Rows::new(Kind::Run, Format::Json, axis, x),
            "samples",
            Some("contacts"),
        ))
    } else if has("rows") && has("critical_speeds_rpm") {
        Ok((
            Rows::new(Kind::Sweep, Format::Json, Axis::Rpm, "rpm"),
            "rows",
            None,
        ))
    } else if has("rows") && has("largest_distance_from_line_of_action_m") {
        Ok((
            Rows::new(
                Kind::Static,
                Format::Json,
                Axis::PinionAngle,
                "pinion_angle_deg",
            ),
            "rows",
            Some("tooth_forces_n"),
        ))
    } else {
        Err(
            "not the JSON of `gearscope run --json`, `sweep --json` or `static --json` (expected \
             the keys `samples` + `peak_to_peak`, `rows` + `critical_speeds_rpm`, or `rows` + \
             `largest_distance_from_line_of_action_m`)"
                .to_string(),
        )
    }
}

/// The (pinion tooth, force [N]) of each contact in the list `key` of the row `item` (at `at`).
fn json_contacts(
    item: &Value,
    key: &str,
    at: &str,
    contacts: &mut Vec<(i64, f64)>,
) -> Result<(), String> {
    let cs = item
        .get(key)
        .and_then(Value::as_array)
        .ok_or_else(|| format!("{at}: `{key}` is not a list"))?;
    for (m, c) in cs.iter().enumerate() {
        let at = format!("{at}.{key}[{m}]");
        let tooth = c
            .get("pinion_tooth")
            .and_then(Value::as_i64)
            .ok_or_else(|| format!("{at}: `pinion_tooth` missing"))?;
        contacts.push((tooth, get_f64(c, "force_n", &at)?));
    }
    Ok(())
}

/// A run's peak-to-peak values, as scalars.
fn run_json_scalars(root: &Value, data: &mut Dataset) -> Result<(), String> {
    let pp = root.get("peak_to_peak").cloned().unwrap_or(Value::Null);
    for key in [
        "pinion_normal_pp_n",
        "pinion_frictional_pp_n",
        "gear_normal_pp_n",
        "gear_frictional_pp_n",
        "max_tooth_force_n",
    ] {
        let name = key.trim_end_matches("_n").trim_end_matches("_pp");
        data.scalars.push(Scalar {
            name: format!("peak_to_peak/{name}"),
            unit: "N",
            value: get_f64(&pp, key, "peak_to_peak")?,
        });
    }
    Ok(())
}

/// A sweep's critical speeds, as scalars.
fn sweep_json_scalars(root: &Value, data: &mut Dataset) -> Result<(), String> {
    let speeds = root
        .get("critical_speeds_rpm")
        .and_then(Value::as_array)
        .ok_or("`critical_speeds_rpm` is not a list")?;
    for s in speeds {
        let (Some(name), Some(rpm)) = (
            s.get(0).and_then(Value::as_str),
            s.get(1).and_then(Value::as_f64),
        ) else {
            return Err("`critical_speeds_rpm`: expected [name, rpm] pairs".to_string());
        };
        data.scalars.push(Scalar {
            name: format!("critical_speed/{name}"),
            unit: "rpm",
            value: rpm,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sweep_csv_is_read_column_by_column() {
        let text = "rpm,pinion_normal_pp_n,pinion_frictional_pp_n,gear_normal_pp_n,\
gear_frictional_pp_n,max_tooth_force_n,converged,cycles,mean_rpm,contact_loss_fraction,\
min_back_flank_clearance_m\n\
1000,1,2,3,4,5,true,30,1000,0,1e-4\n\
1100,11,12,13,14,15,true,30,1100,0,1e-4\n";
        let d = read_csv(text, RunAxis::Time).expect("sweep CSV");
        assert_eq!((d.kind, d.axis), (Kind::Sweep, Axis::Rpm));
        let s = d
            .signals
            .iter()
            .find(|s| s.name == "peak_to_peak/gear_normal")
            .expect("curve");
        assert_eq!(
            (s.x.clone(), s.y.clone()),
            (vec![1000.0, 1100.0], vec![3.0, 13.0])
        );
    }

    #[test]
    fn a_csv_of_another_kind_is_refused_with_what_was_expected() {
        let e = read_csv("pinion_teeth,gear_teeth\n20,30\n", RunAxis::Time).expect_err("kind");
        assert!(e.contains("not a CSV of `gearscope run`"), "{e}");
        assert!(e.contains("pinion_teeth,gear_teeth"), "{e}");
    }
}
