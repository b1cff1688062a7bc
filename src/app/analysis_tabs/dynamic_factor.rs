//! The *Dynamic factor* tab: K_v,sim(n) of the explorer's sweep — the largest dynamic tooth
//! force over the largest static tooth force at the same torque
//! ([`crate::analysis::dynamic_factor::dynamic_factor`]) — beside K_v of ISO 6336-1:2006 method B
//! over speed, with the standard's speed regimes as bands (sub-critical N ≤ N_S, main resonance
//! N_S < N ≤ 1.15, intermediate 1.15 < N < 1.5, super-critical N ≥ 1.5; N = n/n_E1). A speed
//! that did not reach its steady state, or whose value is not finite, is left out and counted.
//! A click picks the speed under the cursor.

use super::{clicked_x, colour_key, colours, jump, Clickable, TabAction, TabInputs};
use crate::analysis::dynamic_factor::{dynamic_factor, DynamicFactorRow, IsoMethodB};
use crate::analysis::sweep::SweepRow;
use crate::app::worker::SweepAnalysis;
use eframe::egui;
use egui_plot::{Line, MarkerShape, Plot, PlotPoints, Points, Span, VLine};

/// Points of the K_v,ISO curve over the sweep's range (a closed form; its kinks at the regime
/// limits fall between two points at most 1/400 of the range apart).
const ISO_CURVE_POINTS: usize = 400;

/// What the tab shows of one sweep.
struct Computed {
    /// The rows of converged speeds with finite values.
    rows: Vec<DynamicFactorRow>,
    /// Speeds left out (not converged, or not finite).
    skipped: usize,
    /// K_v,ISO over the sweep's range: (rpm, K_v).
    iso_curve: Vec<[f64; 2]>,
    iso: IsoMethodB,
    static_force_n: f64,
}

/// State of the Dynamic factor tab.
#[derive(Default)]
pub struct DynamicFactorTab {
    /// `None` before a sweep's analysis arrived; `Err` says why there is none.
    computed: Option<Result<Computed, String>>,
    plot: Clickable,
}

impl DynamicFactorTab {
    /// A new sweep started.
    pub fn clear(&mut self) {
        self.computed = None;
    }

    /// K_v of the sweep's `rows` with its static tooth force and ISO method B.
    pub fn set(&mut self, rows: &[SweepRow], analysis: SweepAnalysis) {
        self.computed = Some(compute(rows, analysis));
    }

    /// The K_v,sim values drawn (converged, finite rows): (rpm, K_v,sim).
    pub fn kv_sim(&self) -> Vec<[f64; 2]> {
        match &self.computed {
            Some(Ok(c)) => c.rows.iter().map(|r| [r.rpm, r.kv_sim]).collect(),
            _ => Vec::new(),
        }
    }

    /// The static tooth force used [N], once computed.
    pub fn static_force_n(&self) -> Option<f64> {
        match &self.computed {
            Some(Ok(c)) => Some(c.static_force_n),
            _ => None,
        }
    }

    /// Where the plot point (rpm, K_v) was drawn [pt] in the last frame.
    pub fn screen_position(&self, rpm: f64, kv: f64) -> Option<egui::Pos2> {
        self.plot.screen_position(rpm, kv)
    }

    pub fn ui(&mut self, ui: &mut egui::Ui, inputs: &TabInputs<'_>) -> Option<TabAction> {
        let c = match &self.computed {
            None if inputs.sweep_rows.is_empty() => {
                ui.label("Dynamic factor: run a speed sweep (Speed sweep tab) first.");
                return None;
            }
            None => {
                ui.label("Dynamic factor: waiting for the sweep's static tooth force.");
                return None;
            }
            Some(Err(e)) => {
                ui.colored_label(colours::MESH_ORDER, format!("Dynamic factor: {e}"));
                return None;
            }
            Some(Ok(c)) => c,
        };
        ui.label(format!(
            "Dynamic factor: K_v,sim = largest dynamic / largest static tooth force ({:.0} N) \
             beside ISO 6336-1 method B (n_E1 = {:.0} rpm, grade {}, K_A = {}; f_pb = {:.1} µm \
             from the {}, f_fα = {:.1} µm from the {}, C_a = {:.1} µm){}",
            c.static_force_n,
            c.iso.n_e1_rpm,
            c.iso.accuracy_grade,
            c.iso.application_factor,
            c.iso.f_pb_um,
            c.iso.f_pb_source.name(),
            c.iso.f_f_alpha_um,
            c.iso.f_f_alpha_source.name(),
            c.iso.tip_relief_um,
            if c.skipped > 0 {
                format!(
                    "; {} speeds left out (not converged or not finite)",
                    c.skipped
                )
            } else {
                String::new()
            }
        ));
        colour_key(
            ui,
            "dynamic_factor",
            &[
                ("K_v,sim (sweep)", colours::KV_SIM),
                ("K_v,ISO method B", colours::KV_ISO),
                ("live run's speed", colours::CURRENT),
            ],
        );
        let current = inputs.current_rpm;
        let bands = regime_bands(&c.iso, &c.iso_curve);
        let shown = crate::app::plot_axes::with_ticks(
            Plot::new("dynamic_factor")
                .x_axis_label("pinion speed [rpm]")
                .y_axis_label("dynamic factor K_v [-]"),
        )
        .show(ui, |p| {
            for (name, range, colour) in bands {
                p.span(Span::new(name, range).fill(colour));
            }
            let sim: Vec<[f64; 2]> = c.rows.iter().map(|r| [r.rpm, r.kv_sim]).collect();
            p.line(Line::new("K_v,sim", PlotPoints::from(sim.clone())).color(colours::KV_SIM));
            p.points(
                Points::new("K_v,sim", PlotPoints::from(sim))
                    .shape(MarkerShape::Circle)
                    .radius(2.5)
                    .color(colours::KV_SIM),
            );
            p.line(
                Line::new("K_v,ISO", PlotPoints::from(c.iso_curve.clone())).color(colours::KV_ISO),
            );
            if current.is_finite() {
                p.vline(VLine::new("live run", current).color(colours::CURRENT));
            }
            clicked_x(p)
        });
        self.plot.drawn(shown.transform);
        crate::app::legend::mark_frame(ui, "dynamic_factor", shown.response.rect);
        jump(shown.inner)
    }
}

/// The tab's rows, ISO curve and counts of one sweep.
fn compute(rows: &[SweepRow], analysis: SweepAnalysis) -> Result<Computed, String> {
    let f_static = analysis.static_max_tooth_force?;
    let iso = analysis.iso?;
    let all = dynamic_factor(rows, f_static, &iso);
    let total = all.len();
    let rows: Vec<DynamicFactorRow> = all
        .into_iter()
        .filter(|r| r.converged && r.kv_sim.is_finite() && r.kv_iso.is_finite())
        .collect();
    let skipped = total - rows.len();
    let (lo, hi) = rows
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| {
            (lo.min(r.rpm), hi.max(r.rpm))
        });
    let iso_curve = if lo < hi {
        (0..=ISO_CURVE_POINTS)
            .map(|i| {
                let n = lo + (hi - lo) * i as f64 / ISO_CURVE_POINTS as f64;
                [n, iso.k_v(n / iso.n_e1_rpm)]
            })
            .filter(|[_, k]| k.is_finite())
            .collect()
    } else {
        rows.iter().map(|r| [r.rpm, r.kv_iso]).collect()
    };
    Ok(Computed {
        rows,
        skipped,
        iso_curve,
        iso,
        static_force_n: f_static,
    })
}

/// The regime bands inside the drawn range: (name, rpm range, fill).
fn regime_bands(
    iso: &IsoMethodB,
    curve: &[[f64; 2]],
) -> Vec<(&'static str, std::ops::RangeInclusive<f64>, egui::Color32)> {
    let (Some(first), Some(last)) = (curve.first(), curve.last()) else {
        return Vec::new();
    };
    let (lo, hi) = (first[0], last[0]);
    let n = iso.n_e1_rpm;
    let limits = [
        ("sub-critical", 0.0, iso.n_s * n, 20),
        ("main resonance", iso.n_s * n, 1.15 * n, 45),
        ("intermediate", 1.15 * n, 1.5 * n, 30),
        ("super-critical", 1.5 * n, f64::INFINITY, 15),
    ];
    limits
        .into_iter()
        .filter_map(|(name, a, b, alpha)| {
            let (a, b) = (a.max(lo), b.min(hi));
            (a < b).then(|| {
                (
                    name,
                    a..=b,
                    egui::Color32::from_rgba_unmultiplied(255, 160, 70, alpha),
                )
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::dynamic_factor::{iso_method_b, IsoSettings};
    use crate::Params;

    fn row(rpm: f64, max_force: f64, converged: bool) -> SweepRow {
        SweepRow {
            rpm,
            pinion_normal_pp_n: 1.0,
            pinion_frictional_pp_n: 1.0,
            gear_normal_pp_n: 1.0,
            gear_frictional_pp_n: 1.0,
            max_tooth_force_n: max_force,
            converged,
            cycles: 10,
            mean_rpm: rpm,
            contact_loss_fraction: 0.0,
            min_back_flank_clearance_m: 1e-4,
        }
    }

    #[test]
    fn unconverged_and_non_finite_speeds_are_left_out_and_counted() {
        let iso = iso_method_b(&Params::default(), &IsoSettings::default()).expect("iso");
        let rows = [
            row(1000.0, 1100.0, true),
            row(2000.0, 1300.0, false),
            row(3000.0, f64::NAN, true),
            row(4000.0, 1500.0, true),
        ];
        let c = compute(
            &rows,
            SweepAnalysis {
                modes: None,
                static_max_tooth_force: Ok(1000.0),
                iso: Ok(iso),
                waterfall: None,
                step_rpm: 1000.0,
            },
        )
        .expect("computed");
        assert_eq!(c.skipped, 2);
        let kv: Vec<[f64; 2]> = c.rows.iter().map(|r| [r.rpm, r.kv_sim]).collect();
        assert_eq!(kv, vec![[1000.0, 1.1], [4000.0, 1.5]]);
        // The ISO curve spans the kept speeds and is the closed form at each point.
        assert_eq!(c.iso_curve.len(), ISO_CURVE_POINTS + 1);
        let [n, k] = c.iso_curve[ISO_CURVE_POINTS / 2];
        assert_eq!(n, 2500.0);
        assert_eq!(k, iso.k_v(2500.0 / iso.n_e1_rpm));
    }

    #[test]
    fn the_regime_bands_meet_at_the_standards_resonance_ratios() {
        let iso = iso_method_b(&Params::default(), &IsoSettings::default()).expect("iso");
        let n = iso.n_e1_rpm;
        // A range from well below N_S to well above N = 1.5: all four bands, in order.
        let curve = [[0.5 * n, 1.0], [2.0 * n, 1.0]];
        let bands = regime_bands(&iso, &curve);
        let names: Vec<&str> = bands.iter().map(|b| b.0).collect();
        assert_eq!(
            names,
            [
                "sub-critical",
                "main resonance",
                "intermediate",
                "super-critical"
            ]
        );
        let ends: Vec<(f64, f64)> = bands.iter().map(|b| (*b.1.start(), *b.1.end())).collect();
        assert_eq!(ends[0], (0.5 * n, iso.n_s * n));
        assert_eq!(ends[1], (iso.n_s * n, 1.15 * n));
        assert_eq!(ends[2], (1.15 * n, 1.5 * n));
        assert_eq!(ends[3], (1.5 * n, 2.0 * n));
        // Each band's regime is the standard's at its middle.
        for ((_, r, _), regime) in bands.iter().zip([
            crate::analysis::dynamic_factor::Regime::Subcritical,
            crate::analysis::dynamic_factor::Regime::MainResonance,
            crate::analysis::dynamic_factor::Regime::Intermediate,
            crate::analysis::dynamic_factor::Regime::Supercritical,
        ]) {
            assert_eq!(iso.regime(0.5 * (r.start() + r.end()) / n), regime);
        }
        // The paper's sweep (600–7000 rpm) lies wholly below N_S: one band.
        assert_eq!(regime_bands(&iso, &[[600.0, 1.0], [7000.0, 1.0]]).len(), 1);
    }
}
