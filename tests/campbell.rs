//! Campbell diagram (analysis::campbell): the mesh harmonics k z_p n/60 crossing the natural
//! frequencies of eqs 41–43 must fall exactly on the critical speeds `modes` reports
//! (ω/z_p and its fractions 1/k), computed here through the other route (frequency in Hz, ray
//! slope) and compared to 1e-9 relative.

use gearscope::analysis::campbell::campbell;
use gearscope::analysis::modes::modes;
use gearscope::Params;

/// The paper's mean mesh stiffness is near 3.3e8 N/m; any positive value tests the identity.
const C: f64 = 3.3e8;

#[test]
fn the_crossings_are_the_critical_speeds_of_modes_and_their_fractions_within_1e_9() {
    let params = Params::default();
    let m = modes(&params, C).unwrap();
    let d = campbell(&m, 0.0, 1e6, 5).unwrap();
    assert_eq!(d.lines.len(), 6);
    assert_eq!(d.crossings.len(), 30);
    for cs in m.critical_speeds() {
        for k in 1..=5u32 {
            let x = d
                .crossings
                .iter()
                .find(|x| x.name == cs.name && x.harmonic == k)
                .unwrap();
            let expected = cs.fraction_rpm(k);
            assert!(
                ((x.rpm - expected) / expected).abs() < 1e-9,
                "{} k={k}: {} vs {expected}",
                cs.name,
                x.rpm
            );
            // The crossing lies on the ray and on the line.
            assert!(((d.ray_hz(k, x.rpm) - x.hz) / x.hz).abs() < 1e-12);
        }
    }
    assert!(d.crossings.windows(2).all(|w| w[0].rpm <= w[1].rpm));
}

#[test]
fn only_crossings_inside_the_speed_range_are_kept() {
    let params = Params::default();
    let m = modes(&params, C).unwrap();
    let d = campbell(&m, 600.0, 7000.0, 5).unwrap();
    assert!(!d.crossings.is_empty());
    assert!(d
        .crossings
        .iter()
        .all(|x| (600.0..=7000.0).contains(&x.rpm)));
    let all = campbell(&m, 0.0, 1e6, 5).unwrap();
    let inside = all
        .crossings
        .iter()
        .filter(|x| (600.0..=7000.0).contains(&x.rpm))
        .count();
    assert_eq!(d.crossings.len(), inside);
}

#[test]
fn a_bad_range_or_harmonic_count_is_refused_naming_the_field() {
    let m = modes(&Params::default(), C).unwrap();
    let e = campbell(&m, 5000.0, 600.0, 5).unwrap_err();
    assert!(e.to_string().contains("to_rpm"), "{e}");
    let e = campbell(&m, 0.0, 600.0, 0).unwrap_err();
    assert!(e.to_string().contains("harmonics"), "{e}");
}
