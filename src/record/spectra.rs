//! Spectra in a recording: the amplitude spectra of a recorded run as one bar chart
//! per signal, and the waterfall of a sweep as one scalar series per signal and order on the
//! `rpm` timeline, so that a viewer plots each order's amplitude over speed.
//!
//! Entity paths (an interface: docs/recordings.md lists them):
//! * `spectra/<signal>`: `BarChart` (static) of the amplitudes A_k [signal unit] of orders
//!   0 < order ≤ max order, the orders as its abscissa;
//! * `sweep/spectra/<signal>/order_<order>`: `Scalars` on `rpm` (whole rpm), with a
//!   `SeriesLines` name "<signal label>, order <order> [<unit>]"; a fractional order is written
//!   with `_` for the point (`order_10_5`).
//!
//! `<signal>` is [`Signal::name`] (`transmission_error`, `gear_bearing_normal`, …).

use super::{paths, sdk_error, send_scalar_series};
use crate::analysis::spectrum::{Signal, Spectrum};
use crate::analysis::waterfall::Waterfall;
use crate::{Error, Result};
use rerun::RecordingStream;
use std::collections::BTreeMap;

/// Root of the run's spectra.
pub const SPECTRA: &str = "spectra";
/// Root of a sweep's waterfall.
pub const SWEEP_SPECTRA: &str = "sweep/spectra";

/// `order_20`, `order_10_5`: an order as an entity path part (at most 6 decimals, no `.`).
pub fn order_key(order: f64) -> String {
    let s = format!("{order:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    format!("order_{}", s.replace('.', "_"))
}

/// `spectra/<signal>`.
pub fn run_spectrum(signal: Signal) -> String {
    format!("{SPECTRA}/{}", signal.name())
}

/// `sweep/spectra/<signal>/order_<order>`.
pub fn waterfall_series(signal: Signal, order: f64) -> String {
    format!("{SWEEP_SPECTRA}/{}/{}", signal.name(), order_key(order))
}

/// Logs each spectrum as a static bar chart of its lines 0 < order ≤ `max_order`.
pub fn log_run_spectra(rec: &RecordingStream, spectra: &[Spectrum], max_order: f64) -> Result<()> {
    for s in spectra {
        let path = run_spectrum(s.signal);
        let lines: Vec<_> = s
            .lines
            .iter()
            .filter(|l| l.bin > 0 && l.order <= max_order + 1e-9)
            .collect();
        if let Some(l) = lines.iter().find(|l| !l.amplitude.is_finite()) {
            return Err(Error::recording(
                path,
                format!("non-finite amplitude at order {}", l.order),
            ));
        }
        let amplitudes: Vec<f64> = lines.iter().map(|l| l.amplitude).collect();
        let orders: Vec<f64> = lines.iter().map(|l| l.order).collect();
        rec.log_static(
            path.as_str(),
            &rerun::BarChart::new(amplitudes).with_abscissa(orders),
        )
        .map_err(|e| sdk_error(&path, e))?;
    }
    Ok(())
}

/// One series of the waterfall: its order and (whole rpm, amplitude) points.
type Track = (f64, Vec<(i64, f64)>);

/// The waterfall's series, keyed by (signal, order key), in signal then order order.
fn tracks(w: &Waterfall) -> Result<BTreeMap<(usize, String), (Signal, Track)>> {
    let mut out: BTreeMap<(usize, String), (Signal, Track)> = BTreeMap::new();
    for c in &w.columns {
        if !(c.rpm.is_finite() && c.rpm >= 0.0) {
            return Err(Error::out_of_range(
                "waterfall rpm",
                c.rpm,
                "finite and ≥ 0 rpm",
            ));
        }
        let rpm = c.rpm.round() as i64;
        for s in &c.spectra {
            let rank = Signal::ALL.iter().position(|x| *x == s.signal).unwrap_or(0);
            for l in s.lines.iter().filter(|l| l.bin > 0) {
                if !l.amplitude.is_finite() {
                    return Err(Error::recording(
                        waterfall_series(s.signal, l.order),
                        format!("non-finite amplitude at {} rpm", c.rpm),
                    ));
                }
                // A key that sorts by order: the order in millionths, zero-padded.
                let key = format!("{:015}", (l.order * 1e6).round() as i64);
                out.entry((rank, key))
                    .or_insert_with(|| (s.signal, (l.order, Vec::new())))
                    .1
                     .1
                    .push((rpm, l.amplitude));
            }
        }
    }
    Ok(out)
}

/// Logs the waterfall: one named scalar series per signal and order on the `rpm` timeline.
pub fn log_waterfall(rec: &RecordingStream, w: &Waterfall) -> Result<()> {
    for (signal, (order, points)) in tracks(w)?.into_values() {
        let path = waterfall_series(signal, order);
        send_scalar_series(
            rec,
            &path,
            &rerun::SeriesLines::new().with_names([format!(
                "{}, order {} [{}]",
                signal.label(),
                order_key(order)
                    .trim_start_matches("order_")
                    .replace('_', "."),
                signal.unit()
            )]),
            [rerun::TimeColumn::new_sequence(
                paths::RPM,
                points.iter().map(|p| p.0),
            )],
            points.iter().map(|p| p.1),
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orders_become_path_parts_without_a_point() {
        assert_eq!(order_key(20.0), "order_20");
        assert_eq!(order_key(10.5), "order_10_5");
        assert_eq!(order_key(1.0 / 3.0), "order_0_333333");
        assert_eq!(
            waterfall_series(Signal::GearBearingNormal, 40.0),
            "sweep/spectra/gear_bearing_normal/order_40"
        );
    }
}
