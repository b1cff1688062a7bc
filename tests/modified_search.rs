//! The fast contact search on modified flanks against the exhaustive one (issue 12, speed).
//!
//! `find_contacts` takes an involute contact's modified contact from an expansion of the depth
//! about the unmodified contact (third order in the geometry, exact in the removals) where the
//! bound on its omitted terms allows, otherwise skips the search where neither flank's removal
//! changes near the contact, and otherwise runs Newton's method on the exact first and second
//! derivatives of the depth, on a trig-free model of the same modified flanks;
//! `find_contacts_exhaustive` runs Brent's method to 1e-12 m and the derivative polish on every
//! pair (its bracket cut where δ' jumps up, at a tip rounding's start or an involute's end
//! under a tip relief, where δ may have two maxima). Both must give the same contacts — teeth,
//! kind, overlap, points, normal, flank coordinates — over a mesh cycle, at several loads (the
//! gear turned back), with and without bearing deflections, for tip and root reliefs of several
//! amounts, lengths and shapes on either or both gears, with per-tooth deviations, and with a
//! measured profile read from CSV text.
//!
//! Tolerances. The expansion decides only where its omitted terms are bounded by 1e-10 m in the
//! overlap (a thousandth of the 0.1 µm) and 1e-8 m in the other flank's roll length
//! (its unit test holds the bounds against the exact model): overlaps within 1e-10 m, at a
//! smooth maximum as on a relief's start. The location of a smooth maximum moves by the
//! omitted terms' slope over the curvature, |δ⁗| |x|³/(6κ) ≈ 1e6 m⁻³ (1.2e-4 m)³/(6 · 17 m⁻¹)
//! ≈ 2e-8 m at the preset's largest shifts x, the other flank's point with it and by its roll
//! length's 1e-8 m, and the normal turns by (ρ_A/g_A)/ℓ ≈ 40 m⁻¹ times that: points and flank
//! coordinates within 5e-8 m, the normal within 5e-6 (measured worst: 4.7e-11 m, 1.8e-8 m,
//! 1.8e-6). Where Newton's method decides, as before: at a smooth maximum the exhaustive
//! search stops at a stationary point of δ(s) located by central differences (h = 1e-7 m),
//! whose rounding noise moves it by ~ε|ρ|/(h|δ''|) ≈ 1e-12 m; Newton's iteration on exact
//! derivatives stops within ~1e-13 m of it; δ is flat there, so the overlaps differ by ~1e-17 m
//! (below the expansion's tolerance by far). Where the fast path gives up (a measured profile)
//! it runs the exhaustive search itself, bit for bit. The bound is 0.1 µm (for the
//! 50 µm relief below as for the others).

use gearscope::contact::kinematics::find_contacts_exhaustive;
use gearscope::contact::{find_contacts, BearingDeflection, Contact, MeshKinematics};
use gearscope::geometry::modification::{
    parse_profile_csv, FlankModification, MeasuredProfile, Relief, ReliefShape, ToothValues,
};
use gearscope::geometry::GearPair;
use gearscope::Params;
use std::f64::consts::TAU;

const OVERLAP_TOL: f64 = 1e-10;
/// At a maximum on a relief's start (a kink of δ) the exhaustive search's Brent bracket ends
/// within ~4e-12 m of it, where δ's one-sided slopes are at most (C/L)(g/ρ) ≤ 0.05 of the cases
/// here (2e-13 m); the fast search puts such a contact on the break itself, with the
/// expansion's 1e-10 m where that decides.
const KINK_OVERLAP_TOL: f64 = 1e-10;
const POINT_TOL: f64 = 5e-8;
const NORMAL_TOL: f64 = 5e-6;

fn relief(amount_um: f64, length_mm: f64, shape: ReliefShape) -> Relief {
    Relief {
        amount: amount_um * 1e-6,
        roll_length: length_mm * 1e-3,
        shape,
    }
}

/// The modification sets compared: (name, pinion, gear).
fn cases() -> Vec<(&'static str, FlankModification, FlankModification)> {
    use ReliefShape::{Linear, Parabolic};
    let none = FlankModification::default();
    let tip = |a, l, s| FlankModification {
        tip_relief: relief(a, l, s),
        ..none
    };
    let root = |a, l, s| FlankModification {
        root_relief: relief(a, l, s),
        ..none
    };
    let both = |a, l, s| FlankModification {
        tip_relief: relief(a, l, s),
        root_relief: relief(a, l, s),
        ..none
    };
    let mut deviations = tip(15.0, 7.7, Linear);
    let mut pitch = [0.0; 20];
    let mut offsets = [0.0; 20];
    for k in 0..20 {
        pitch[k] = 4e-6 * ((k * 7 % 5) as f64 - 2.0);
        offsets[k] = 3e-6 * ((k * 3 % 4) as f64);
    }
    deviations.pitch_deviations = ToothValues::new(&pitch).unwrap();
    deviations.flank_offsets = ToothValues::new(&offsets).unwrap();
    deviations.eccentricity = 12e-6;
    deviations.eccentricity_phase = 0.7;
    vec![
        (
            "preset: 15 µm linear tip relief over 7.7 mm, both",
            tip(15.0, 7.7, Linear),
            tip(15.0, 7.7, Linear),
        ),
        (
            "50 µm linear tip relief over 2 mm, pinion",
            tip(50.0, 2.0, Linear),
            none,
        ),
        (
            "30 µm parabolic tip relief over 5 mm, gear",
            none,
            tip(30.0, 5.0, Parabolic),
        ),
        (
            "20 µm linear root relief over 4 mm on the pinion, 40 µm tip relief over 10 mm on the gear",
            root(20.0, 4.0, Linear),
            tip(40.0, 10.0, Linear),
        ),
        (
            "10 µm parabolic tip and root reliefs over 6 mm, both",
            both(10.0, 6.0, Parabolic),
            both(10.0, 6.0, Parabolic),
        ),
        (
            "76 µm linear tip relief over 12 mm, both",
            tip(76.0, 12.0, Linear),
            tip(76.0, 12.0, Linear),
        ),
        (
            "preset relief with pitch deviations, flank offsets and eccentricity on the pinion",
            deviations,
            tip(15.0, 7.7, Linear),
        ),
    ]
}

/// A measured profile on both gears: a 25 µm linear tip relief over 6 mm sampled every 0.5 mm
/// as CSV text, read by the CSV reader.
fn measured(kin: &MeshKinematics) -> (FlankModification, FlankModification) {
    let build = |profile: &gearscope::geometry::ToothProfile| {
        let (form, end) = profile.involute_roll_range();
        let start = end - 6e-3;
        let mut csv = String::from("roll_length_mm,deviation_um\n");
        let mut rho = form;
        while rho < end + 0.25e-3 {
            let dev = 25.0 * ((rho - start) / 6e-3).max(0.0);
            csv.push_str(&format!("{},{}\n", rho * 1e3, dev));
            rho += 0.5e-3;
        }
        let samples = parse_profile_csv(&csv).unwrap();
        FlankModification {
            measured_profile: MeasuredProfile::new("relief.csv", &samples).unwrap(),
            ..FlankModification::default()
        }
    };
    (build(kin.pinion_profile()), build(kin.gear_profile()))
}

/// Worst differences between the two searches over the configurations, and how many contacts
/// the modification moved off the involute contact (by more than 1 nm) and how many it did not.
#[derive(Default, Debug)]
struct Tally {
    contacts: usize,
    moved: usize,
    overlap: f64,
    point: f64,
    normal: f64,
    /// Contacts on a relief's start, and their worst overlap difference.
    kinks: usize,
    kink_overlap: f64,
}

/// Whether a contact lies on a break of either gear's removal (to 1e-10 m in roll length).
fn on_a_break(kin: &MeshKinematics, c: &Contact) -> bool {
    let Some((p, g)) = kin.modifiers() else {
        return false;
    };
    let roll = |base: f64, s: f64| (2.0 * base * s).sqrt();
    let rho_p = roll(kin.pinion_profile().gear().base_radius, c.flank_pinion);
    let rho_g = roll(kin.gear_profile().gear().base_radius, c.flank_gear);
    p.breaks().iter().any(|b| (b - rho_p).abs() < 1e-10)
        || g.breaks().iter().any(|b| (b - rho_g).abs() < 1e-10)
}

fn assert_same(
    kin: &MeshKinematics,
    name: &str,
    fast: &[Contact],
    slow: &[Contact],
    what: &str,
    tally: &mut Tally,
) {
    assert_eq!(
        fast.len(),
        slow.len(),
        "{name}, {what}: {fast:?} against {slow:?}"
    );
    for (a, b) in fast.iter().zip(slow) {
        assert_eq!(
            (a.pinion_tooth, a.gear_tooth, a.kind),
            (b.pinion_tooth, b.gear_tooth, b.kind),
            "{name}, {what}"
        );
        let d_overlap = (a.overlap - b.overlap).abs();
        let d_point = [
            (a.point_pinion[0] - b.point_pinion[0]).abs(),
            (a.point_pinion[1] - b.point_pinion[1]).abs(),
            (a.point_gear[0] - b.point_gear[0]).abs(),
            (a.point_gear[1] - b.point_gear[1]).abs(),
            (a.flank_pinion - b.flank_pinion).abs(),
            (a.flank_gear - b.flank_gear).abs(),
        ]
        .into_iter()
        .fold(0.0, f64::max);
        let d_normal = (a.normal[0] - b.normal[0]).hypot(a.normal[1] - b.normal[1]);
        let kink = on_a_break(kin, a);
        let overlap_tol = if kink { KINK_OVERLAP_TOL } else { OVERLAP_TOL };
        assert!(
            d_overlap <= overlap_tol && d_point <= POINT_TOL && d_normal <= NORMAL_TOL,
            "{name}, {what}, teeth {:?}: overlap {:e} against {:e} (diff {d_overlap:e}), \
             worst point/flank difference {d_point:e}, normal {d_normal:e}",
            (a.pinion_tooth, a.gear_tooth),
            a.overlap,
            b.overlap
        );
        tally.normal = tally.normal.max(d_normal);
        tally.contacts += 1;
        if kink {
            tally.kinks += 1;
            tally.kink_overlap = tally.kink_overlap.max(d_overlap);
        } else {
            tally.overlap = tally.overlap.max(d_overlap);
        }
        tally.point = tally.point.max(d_point);
    }
}

/// Compares the searches for one modification set over one mesh cycle, three loads and two
/// deflection states; returns the tally.
fn compare(name: &str, pinion: FlankModification, gear: FlankModification) -> Tally {
    let mut params = Params::default();
    params.pinion.modification = pinion;
    params.gear.modification = gear;
    let kin = MeshKinematics::new(&GearPair::new(&params)).unwrap();
    let ideal = MeshKinematics::new(&GearPair::new(&Params::default())).unwrap();
    let g_g = kin.gear_profile().gear().base_radius;
    let deflections = [
        BearingDeflection::default(),
        BearingDeflection {
            pinion_x: 20e-6,
            pinion_y: -35e-6,
            gear_x: -15e-6,
            gear_y: 25e-6,
        },
    ];
    let (mut fast, mut slow, mut reference) = (Vec::new(), Vec::new(), Vec::new());
    let mut tally = Tally::default();
    let steps = 181;
    for i in 0..steps {
        // One mesh cycle (2π/20) and a little beyond, off the grid of the pitch.
        let gamma_p = -0.6 * TAU / 20.0 + 1.2 * TAU / 20.0 * f64::from(i) / f64::from(steps - 1);
        for load in [0.0, 12e-6, 45e-6] {
            let gamma_g = kin.rigid_gear_angle(gamma_p) - load / g_g;
            for d in &deflections {
                let what = format!("Γp = {gamma_p:.6} rad, load {load:e} m, deflection {d:?}");
                find_contacts(&kin, gamma_p, gamma_g, d, 1e-4, &mut fast);
                find_contacts_exhaustive(&kin, gamma_p, gamma_g, d, 1e-4, &mut slow);
                assert_same(&kin, name, &fast, &slow, &what, &mut tally);
                find_contacts(&ideal, gamma_p, gamma_g, d, 1.0, &mut reference);
                for c in &fast {
                    let moved = reference
                        .iter()
                        .find(|r| (r.pinion_tooth, r.gear_tooth) == (c.pinion_tooth, c.gear_tooth))
                        .is_some_and(|r| {
                            (r.flank_pinion - c.flank_pinion).abs() > 1e-9
                                || (r.flank_gear - c.flank_gear).abs() > 1e-9
                        });
                    tally.moved += usize::from(moved);
                }
            }
        }
    }
    eprintln!("{name}: {tally:?}");
    tally
}

#[test]
fn the_fast_search_gives_the_contacts_of_the_exhaustive_one_for_reliefs_and_deviations() {
    let in_place = |m: &FlankModification| {
        m.pitch_deviations.is_empty() && m.flank_offsets.is_empty() && m.eccentricity == 0.0
    };
    for (name, pinion, gear) in cases() {
        let t = compare(name, pinion, gear);
        // The cases exercise both the search (contacts the relief moves off the involute
        // contact) and, with the teeth in place, the skipped search (contacts it leaves).
        assert!(t.moved > 20, "{name}: {t:?}");
        if in_place(&pinion) && in_place(&gear) {
            assert!(t.contacts > t.moved + 20, "{name}: {t:?}");
        }
    }
}

#[test]
fn the_fast_search_gives_the_contacts_of_the_exhaustive_one_for_a_measured_profile() {
    let kin = MeshKinematics::new(&GearPair::new(&Params::default())).unwrap();
    let (pinion, gear) = measured(&kin);
    let t = compare("measured profile from CSV, both", pinion, gear);
    assert!(t.moved > 20, "{t:?}");
}
