//! The charts of the analyses, in the style of the paper's figures: the static tooth forces
//! over the pinion angle (Fig. 6), a steady-state time history (Fig. 7), the peak-to-peak
//! bearing forces over speed with the critical speeds of eqs 41–43 marked (Figs 8–15), the
//! Campbell diagram with a sweep's response on top, and the waterfall colour map.
//! Values are SI inside; the charts convert to the axis units they name (deg, ms, µm, dB).

use super::heatmap::HeatMap;
use super::{Chart, Marker, SecondaryAxis, Series, Style};
use gearscope::analysis::campbell::Campbell;
use gearscope::analysis::dynamic_factor::{DynamicFactorRow, IsoMethodB};
use gearscope::analysis::spectrum::{Signal, Spectrum};
use gearscope::analysis::static_mesh::StaticSolution;
use gearscope::analysis::steady_state::SteadyState;
use gearscope::analysis::sweep::{SweepCurve, SweepRow};
use gearscope::analysis::waterfall::Waterfall;
use std::collections::BTreeSet;

/// The curves of a sweep figure: (curve, legend, paper figure).
const SWEEP_CURVES: [(SweepCurve, &str); 4] = [
    (SweepCurve::PinionNormal, "pinion bearing, normal (Fig. 8)"),
    (SweepCurve::GearNormal, "gear bearing, normal (Fig. 9)"),
    (
        SweepCurve::PinionFrictional,
        "pinion bearing, frictional (Fig. 10)",
    ),
    (
        SweepCurve::GearFrictional,
        "gear bearing, frictional (Fig. 11)",
    ),
];

/// Figs 8–15: the peak-to-peak bearing forces over speed [N], the largest tooth force (Fig. 13)
/// on the right axis, and a marker at each critical speed `critical` (name, rpm).
pub fn sweep_chart(rows: &[SweepRow], critical: &[(String, f64)], title: &str) -> Chart {
    let series = SWEEP_CURVES
        .iter()
        .map(|&(curve, label)| Series {
            label: label.into(),
            points: rows.iter().map(|r| (r.rpm, r.value(curve))).collect(),
            style: Style::Line,
            colour: None,
        })
        .collect();
    Chart {
        title: title.into(),
        x_label: "pinion speed n [rpm]".into(),
        y_label: "bearing force, peak-to-peak [N]".into(),
        series,
        markers: critical
            .iter()
            .map(|(name, rpm)| Marker {
                x: *rpm,
                label: name.clone(),
            })
            .collect(),
        secondary: Some(SecondaryAxis {
            label: "largest tooth force [N]".into(),
            series: vec![Series {
                label: "largest tooth force (Fig. 13, right axis)".into(),
                points: rows.iter().map(|r| (r.rpm, r.max_tooth_force_n)).collect(),
                style: Style::Dashed,
                colour: Some((90, 90, 90)),
            }],
            range: None,
        }),
        ..Chart::default()
    }
}

/// Fig. 6: the static force on each pinion tooth that meshes over the range [N] and the pinion
/// bearing forces, over the pinion angle [deg].
pub fn static_chart(rows: &[StaticSolution], title: &str) -> Chart {
    let teeth: BTreeSet<i32> = rows
        .iter()
        .flat_map(|r| r.contacts.iter().map(|c| c.loaded.contact.pinion_tooth))
        .collect();
    let mut series: Vec<Series> = teeth
        .iter()
        .map(|&k| Series {
            label: format!("force on pinion tooth {k}"),
            points: rows
                .iter()
                .map(|r| {
                    let f: f64 = r
                        .contacts
                        .iter()
                        .filter(|c| c.loaded.contact.pinion_tooth == k)
                        .map(|c| c.loaded.force)
                        .sum();
                    (r.pinion_angle.to_degrees(), f)
                })
                .collect(),
            style: Style::Line,
            colour: None,
        })
        .collect();
    series.push(Series {
        label: "pinion bearing force, normal".into(),
        points: rows
            .iter()
            .map(|r| (r.pinion_angle.to_degrees(), r.bearing_forces.pinion.normal))
            .collect(),
        style: Style::Dashed,
        colour: Some((40, 40, 40)),
    });
    series.push(Series {
        label: "pinion bearing force, frictional".into(),
        points: rows
            .iter()
            .map(|r| {
                (
                    r.pinion_angle.to_degrees(),
                    r.bearing_forces.pinion.frictional,
                )
            })
            .collect(),
        style: Style::Dashed,
        colour: Some((150, 150, 150)),
    });
    Chart {
        title: title.into(),
        x_label: "pinion angle Γp [deg]".into(),
        y_label: "force [N]".into(),
        series,
        ..Chart::default()
    }
}

/// Fig. 7: the steady-state tooth forces of every pinion tooth in contact and the pinion
/// bearing forces over the output window's time [ms from its start].
pub fn run_chart(run: &SteadyState, title: &str) -> Chart {
    let s = &run.history.samples;
    let t0 = s.first().map_or(0.0, |x| x.time);
    let ms = |t: f64| (t - t0) * 1e3;
    let teeth: BTreeSet<i32> = s
        .iter()
        .flat_map(|x| {
            x.contacts
                .iter()
                .filter(|c| !c.back_flank)
                .map(|c| c.contact.pinion_tooth)
        })
        .collect();
    let mut series: Vec<Series> = teeth
        .iter()
        .map(|&k| Series {
            label: format!("force on pinion tooth {k}"),
            points: s
                .iter()
                .map(|x| {
                    let f: f64 = x
                        .contacts
                        .iter()
                        .filter(|c| !c.back_flank && c.contact.pinion_tooth == k)
                        .map(|c| c.elastic_force)
                        .sum();
                    (ms(x.time), f)
                })
                .collect(),
            style: Style::Line,
            colour: None,
        })
        .collect();
    for (label, grey, f) in [
        (
            "pinion bearing force, normal",
            40,
            (|x: &gearscope::analysis::steady_state::HistorySample| x.bearing_forces.pinion.normal)
                as fn(&_) -> f64,
        ),
        ("pinion bearing force, frictional", 150, |x| {
            x.bearing_forces.pinion.frictional
        }),
    ] {
        series.push(Series {
            label: label.into(),
            points: s.iter().map(|x| (ms(x.time), f(x))).collect(),
            style: Style::Dashed,
            colour: Some((grey, grey, grey)),
        });
    }
    Chart {
        title: title.into(),
        x_label: "time t [ms] from the start of the steady-state window".into(),
        y_label: "force [N]".into(),
        series,
        ..Chart::default()
    }
}

/// The Campbell diagram: the natural frequencies as lines, the mesh harmonics k z_p n/60 as
/// rays, their crossings, and (when given) one sweep curve on the right axis over the same
/// speeds: (legend, points (rpm, value [N])).
pub fn campbell_chart(d: &Campbell, response: Option<(&str, Vec<(f64, f64)>)>) -> Chart {
    let mut series: Vec<Series> = d
        .lines
        .iter()
        .map(|l| Series {
            label: format!("{} = {:.0} Hz", l.name, l.hz),
            points: vec![(d.from_rpm, l.hz), (d.to_rpm, l.hz)],
            style: Style::Line,
            colour: None,
        })
        .collect();
    let top = d.lines.iter().map(|l| l.hz).fold(0.0, f64::max) * 1.15;
    let mut notes = Vec::new();
    for k in 1..=d.harmonics {
        // Clip each ray at the top of the frequency axis.
        let n_top = (60.0 * top / (f64::from(k) * f64::from(d.pinion_teeth))).min(d.to_rpm);
        series.push(Series {
            label: if k == 1 {
                "mesh harmonics k z_p n/60, k = 1…".to_string() + &d.harmonics.to_string()
            } else {
                String::new()
            },
            points: vec![
                (d.from_rpm, d.ray_hz(k, d.from_rpm)),
                (n_top, d.ray_hz(k, n_top)),
            ],
            style: Style::Dashed,
            colour: Some((120, 120, 120)),
        });
        // The label just inside the end of the ray (the right edge would cut it).
        let n_label = n_top - 0.05 * (d.to_rpm - d.from_rpm);
        notes.push((n_label, d.ray_hz(k, n_label), format!("k = {k}")));
    }
    series.push(Series {
        label: "crossings (critical speeds)".into(),
        points: d.crossings.iter().map(|x| (x.rpm, x.hz)).collect(),
        style: Style::Points,
        colour: Some((0, 0, 0)),
    });
    let secondary = response.map(|(label, points)| SecondaryAxis {
        label: "sweep response, peak-to-peak [N]".into(),
        series: vec![Series {
            label: format!("{label} (right axis)"),
            points: points
                .into_iter()
                .filter(|(n, _)| (d.from_rpm..=d.to_rpm).contains(n))
                .collect(),
            style: Style::Line,
            colour: Some((200, 30, 30)),
        }],
        range: None,
    });
    Chart {
        title: "Campbell diagram".into(),
        x_label: "pinion speed n [rpm]".into(),
        y_label: "frequency [Hz]".into(),
        series,
        x_range: Some((d.from_rpm, d.to_rpm)),
        y_range: Some((0.0, top)),
        notes,
        secondary,
        ..Chart::default()
    }
}

/// Dynamic range of the waterfall's colour scale [dB]: the largest amplitude down to 1/1000.
pub const WATERFALL_RANGE_DB: f64 = 60.0;

/// The waterfall of `signal`: speed × order, colour 20 log10(A / 1 unit) [dB], over the top
/// [`WATERFALL_RANGE_DB`] (order 0, the mean, left out). `None` when no column has the signal.
pub fn waterfall_map(w: &Waterfall, signal: Signal) -> Option<HeatMap> {
    let columns: Vec<(f64, &gearscope::analysis::spectrum::Spectrum)> = w
        .columns
        .iter()
        .filter_map(|c| Some((c.rpm, c.spectra.iter().find(|s| s.signal == signal)?)))
        .collect();
    let first = columns.first()?.1;
    // Every column shares the record length in mesh cycles, so the same orders.
    let orders: Vec<f64> = first.lines.iter().skip(1).map(|l| l.order).collect();
    if orders.is_empty() {
        return None;
    }
    // A zero amplitude takes the bottom of the scale (f64::MIN is finite: it is clamped there).
    let db = |a: f64| if a > 0.0 { 20.0 * a.log10() } else { f64::MIN };
    let values: Vec<Vec<f64>> = columns
        .iter()
        .map(|(_, s)| {
            orders
                .iter()
                .map(|&o| s.at_order(o).map_or(f64::NAN, |l| db(l.amplitude)))
                .collect()
        })
        .collect();
    let top = values
        .iter()
        .flatten()
        .filter(|v| v.is_finite() && **v > f64::MIN)
        .fold(f64::NEG_INFINITY, |a, &b| a.max(b));
    if !top.is_finite() {
        return None;
    }
    Some(HeatMap {
        title: format!("Waterfall: {} over speed and order", signal.label()),
        x_label: "pinion speed n [rpm]".into(),
        y_label: "order of the pinion rotation [-]".into(),
        value_label: format!("amplitude [dB re 1 {}]", signal.unit()),
        x: columns.iter().map(|c| c.0).collect(),
        y: orders,
        values,
        range: Some((top - WATERFALL_RANGE_DB, top)),
        column_scale: None,
    })
}

/// [`waterfall_map`] over speed and frequency: each speed's orders drawn at order · n / 60 Hz.
pub fn waterfall_map_hz(w: &Waterfall, signal: Signal) -> Option<HeatMap> {
    let map = waterfall_map(w, signal)?;
    Some(HeatMap {
        title: format!("Waterfall: {} over speed and frequency", signal.label()),
        y_label: "frequency f [Hz]".into(),
        column_scale: Some(map.x.iter().map(|rpm| rpm / 60.0).collect()),
        ..map
    })
}

/// Spectrum bars over order (lines 1 ..= `max_order`) of the spectra that share the first
/// one's unit (one amplitude axis per figure).
pub fn spectrum_chart(spectra: &[Spectrum], max_order: f64, rpm: f64) -> Chart {
    let unit = spectra.first().map_or("", |s| s.signal.unit());
    let series = spectra
        .iter()
        .filter(|s| s.signal.unit() == unit)
        .map(|s| Series {
            label: s.signal.label().to_string(),
            points: s
                .lines
                .iter()
                .filter(|l| l.bin > 0 && l.order <= max_order + 1e-9)
                .map(|l| (l.order, l.amplitude))
                .collect(),
            style: Style::Stems,
            colour: None,
        })
        .collect();
    Chart {
        title: format!("Amplitude spectrum at {rpm} rpm"),
        x_label: "order of the pinion rotation [-]".into(),
        y_label: format!("amplitude [{unit}]"),
        series,
        x_range: Some((0.0, max_order * 1.02)),
        ..Chart::default()
    }
}

/// K_v,sim and ISO 6336-1 method B's K_v over speed, n_E1 marked.
pub fn dynamic_factor_chart(rows: &[DynamicFactorRow], iso: &IsoMethodB) -> Chart {
    Chart {
        title: "Dynamic factor over speed".into(),
        x_label: "pinion speed n [rpm]".into(),
        y_label: "dynamic factor K_v [-]".into(),
        series: vec![
            Series {
                label: "K_v,sim = max dynamic / max static tooth force".into(),
                points: rows.iter().map(|r| (r.rpm, r.kv_sim)).collect(),
                style: Style::Line,
                colour: None,
            },
            Series {
                label: "K_v, ISO 6336-1 method B".into(),
                points: rows.iter().map(|r| (r.rpm, r.kv_iso)).collect(),
                style: Style::Dashed,
                colour: None,
            },
        ],
        markers: vec![Marker {
            x: iso.n_e1_rpm,
            label: format!("n_E1 = {:.0} rpm", iso.n_e1_rpm),
        }],
        ..Chart::default()
    }
}

/// The frictional peak-to-peak bearing forces of a sweep (Figs 10–11), `sweep_pinion` and
/// `sweep_gear` as (rpm, ΔF_f [N]) (empty: no sweep), with the estimate of eqs 44–47 at its
/// speeds ω_f/i as points: `pinion`, `gear` as (rpm, ΔF_f [N]).
pub fn friction_estimate_chart(
    sweep_pinion: &[(f64, f64)],
    sweep_gear: &[(f64, f64)],
    pinion: &[(f64, f64)],
    gear: &[(f64, f64)],
) -> Chart {
    Chart {
        title: "Frictional bearing forces: sweep and the estimate of eqs 44–47".into(),
        x_label: "pinion speed n [rpm]".into(),
        y_label: "bearing force, frictional, peak-to-peak [N]".into(),
        series: [
            Series {
                label: "pinion, sweep (Fig. 10)".into(),
                points: sweep_pinion.to_vec(),
                style: Style::Line,
                colour: Some((31, 119, 180)),
            },
            Series {
                label: "gear, sweep (Fig. 11)".into(),
                points: sweep_gear.to_vec(),
                style: Style::Line,
                colour: Some((214, 39, 40)),
            },
            Series {
                label: "pinion, estimate at ω_p,f / i (eq 47)".into(),
                points: pinion.to_vec(),
                style: Style::Points,
                colour: Some((31, 119, 180)),
            },
            Series {
                label: "gear, estimate at ω_g,f / i (eq 47)".into(),
                points: gear.to_vec(),
                style: Style::Points,
                colour: Some((214, 39, 40)),
            },
        ]
        .into_iter()
        .filter(|s| !s.points.is_empty())
        .collect(),
        ..Chart::default()
    }
}

/// The loaded mesh stiffness Σ F_i / δ over one mesh cycle (`gearscope stiffness`), in 1e8 N/m,
/// beside ISO 6336-1's c_γα · b (the mean it predicts) as a dashed level.
pub fn stiffness_chart(
    points: &[gearscope::compliance::stiffness::StaticMeshPoint],
    iso_mean: f64,
    title: &str,
) -> Chart {
    let angles: Vec<f64> = points.iter().map(|p| p.pinion_angle.to_degrees()).collect();
    let (lo, hi) = angles
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    Chart {
        title: title.into(),
        x_label: "pinion angle Γp [°]".into(),
        y_label: "mesh stiffness ΣF/δ [1e8 N/m]".into(),
        series: vec![
            Series {
                label: "finite element + Hertz".into(),
                points: points
                    .iter()
                    .map(|p| (p.pinion_angle.to_degrees(), p.mesh_stiffness / 1e8))
                    .collect(),
                style: Style::Line,
                colour: Some((31, 119, 180)),
            },
            Series {
                label: "ISO 6336-1: c_γα b".into(),
                points: vec![(lo, iso_mean / 1e8), (hi, iso_mean / 1e8)],
                style: Style::Line,
                colour: Some((214, 39, 40)),
            },
        ],
        ..Chart::default()
    }
}
