//! Entity paths and timeline names of a gearscope recording: a noun hierarchy, documented in the
//! docs/recordings.md. A transform on `world/pinion` moves everything below it.
//!
//! | path | archetype | when |
//! |---|---|---|
//! | `world` | Transform3D (reflection y → −y, so y is up in the 2-D view) | static |
//! | `world/pinion`, `world/gear` | Transform3D: rotation + (exaggerated) deflected centre | per frame |
//! | `world/backdrop` | LineStrips2D, one strip as wide as the scene: the explorer's background | static |
//! | `world/{pinion,gear}/fill` | LineStrips2D, scanline strips filling the gear body, local frame | static |
//! | `world/{pinion,gear}/outline` | LineStrips2D, whole gear, local frame | static |
//! | `world/{pinion,gear}/circles/{base,pitch,tip,root}` | LineStrips2D, local frame | static |
//! | `world/line_of_action` | LineStrips2D, tangent point to tangent point | static |
//! | `world/path_of_contact/theoretical` | LineStrips2D, between the tip circles | static |
//! | `world/labels` | Points2D, the one label ("line of action", at the pinion's tangent point) | static |
//! | `world/contacts/points` | Points2D, colour = contact type, radius grows with force, label = tooth pair | per frame |
//! | `world/contacts/forces` | Arrows2D along the contact normal (force on the gear) | per frame |
//! | `world/contacts/path/p{i}_g{j}` | LineStrips2D, the loaded contact points of one tooth meeting so far (unwrapped tooth indices) | when that meeting moves |
//! | `traces/tooth_force/p{i}_g{j}` | Scalars [N], physical pinion tooth i meets gear tooth j | per frame |
//! | `traces/overlap/p{i}_g{j}` | Scalars [m] | per frame |
//! | `traces/mesh_stiffness` | Scalars [N/m] | per frame |
//! | `traces/transmission_error` | Scalars [m] | per frame |
//! | `traces/bearing_force/{pinion,gear}/{normal,frictional}` | Scalars [N] | per frame |
//! | `config/parameters` | TextDocument (markdown with the TOML of the parameters) | static |
//! | `config/recording` | TextDocument (speed, decimation, exaggeration, scales) | static |
//! | `analysis/critical_speeds` | TextDocument (table of critical pinion speeds) | static |
//! | `sweep/peak_to_peak/{pinion_normal,pinion_frictional,gear_normal,gear_frictional,max_tooth_force}` | Scalars [N] on `rpm` | per speed |
//! | `sweep/critical_speeds/{label}` | Scalars 0 at the critical speed, drawn as a marker | on `rpm` |
//! | `events/log` | TextLog, one entry per contact event (entry, exit, separation, …) | at the event's time |
//! | `world/events/{kind}` | Points2D, every event of that kind so far, at its contact point | at the event's time |
//! | `config/modification` | TextDocument (markdown: both gears' flank modifications) | static |

/// Timeline of simulated time (duration, seconds).
pub const TIME: &str = "time";
/// Timeline of the pinion angle Γ_p (sequence, integer millidegrees).
pub const PINION_ANGLE: &str = "pinion_angle";
/// Timeline of a sweep's pinion speed (sequence, whole rpm).
pub const RPM: &str = "rpm";

pub const WORLD: &str = "world";
pub const PINION: &str = "world/pinion";
pub const GEAR: &str = "world/gear";
pub const PINION_OUTLINE: &str = "world/pinion/outline";
pub const GEAR_OUTLINE: &str = "world/gear/outline";
pub const LINE_OF_ACTION: &str = "world/line_of_action";
pub const PATH_OF_CONTACT_THEORETICAL: &str = "world/path_of_contact/theoretical";
pub const CONTACT_POINTS: &str = "world/contacts/points";
pub const CONTACT_FORCES: &str = "world/contacts/forces";
pub const CONTACT_PATH: &str = "world/contacts/path";
pub const BACKDROP: &str = "world/backdrop";
pub const LABELS: &str = "world/labels";

/// `world/{gear}/fill` for `gear` = `"pinion"` or `"gear"`.
pub fn fill(gear: &str) -> String {
    format!("world/{gear}/fill")
}

/// `world/{gear}/outline` for `gear` = `"pinion"` or `"gear"`.
pub fn outline(gear: &str) -> String {
    format!("world/{gear}/outline")
}

/// The path of contact of one tooth meeting (pinion tooth `p`, gear tooth `g`, unwrapped).
pub fn contact_path_meeting(p: i32, g: i32) -> String {
    format!("{CONTACT_PATH}/p{p}_g{g}")
}

pub const MESH_STIFFNESS: &str = "traces/mesh_stiffness";
pub const TRANSMISSION_ERROR: &str = "traces/transmission_error";
pub const PINION_BEARING_NORMAL: &str = "traces/bearing_force/pinion/normal";
pub const PINION_BEARING_FRICTIONAL: &str = "traces/bearing_force/pinion/frictional";
pub const GEAR_BEARING_NORMAL: &str = "traces/bearing_force/gear/normal";
pub const GEAR_BEARING_FRICTIONAL: &str = "traces/bearing_force/gear/frictional";

pub const CONFIG_PARAMETERS: &str = "config/parameters";
pub const CONFIG_RECORDING: &str = "config/recording";
pub const CRITICAL_SPEEDS: &str = "analysis/critical_speeds";

pub const SWEEP_PEAK_TO_PEAK: &str = "sweep/peak_to_peak";
pub const SWEEP_CRITICAL_SPEEDS: &str = "sweep/critical_speeds";

/// Names of the reference circles, in the order of their entities.
pub const CIRCLE_NAMES: [&str; 4] = ["base", "pitch", "tip", "root"];

/// `world/{gear}/circles/{name}` for `gear` = `"pinion"` or `"gear"`.
pub fn circle(gear: &str, name: &str) -> String {
    format!("world/{gear}/circles/{name}")
}

/// Physical tooth pair of a contact: tooth indices reduced modulo the numbers of teeth, so that
/// a run of any length creates at most lcm(z_p, z_g) series.
pub fn tooth_pair(
    pinion_tooth: i32,
    gear_tooth: i32,
    pinion_teeth: u32,
    gear_teeth: u32,
) -> String {
    let zp = i64::from(pinion_teeth.max(1));
    let zg = i64::from(gear_teeth.max(1));
    format!(
        "p{}_g{}",
        i64::from(pinion_tooth).rem_euclid(zp),
        i64::from(gear_tooth).rem_euclid(zg)
    )
}

/// `traces/tooth_force/{pair}`.
pub fn tooth_force(pair: &str) -> String {
    format!("traces/tooth_force/{pair}")
}

/// `traces/overlap/{pair}`.
pub fn overlap(pair: &str) -> String {
    format!("traces/overlap/{pair}")
}

/// `sweep/peak_to_peak/{quantity}`.
pub fn sweep_peak_to_peak(quantity: &str) -> String {
    format!("{SWEEP_PEAK_TO_PEAK}/{quantity}")
}

/// `sweep/critical_speeds/{label}`, the label reduced to `[a-z0-9_]`.
pub fn sweep_critical_speed(label: &str) -> String {
    let clean: String = label
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    format!("{SWEEP_CRITICAL_SPEEDS}/{clean}")
}

/// `events/log`: a TextLog entry at each contact event's time.
pub const EVENTS_LOG: &str = "events/log";
/// `world/events`: the contact events' points, one entity per kind.
pub const EVENT_POINTS: &str = "world/events";
/// `config/modification`: TextDocument (markdown) of both gears' flank modifications, static.
pub const CONFIG_MODIFICATION: &str = "config/modification";

/// `world/events/{kind}` (`entry`, `exit`, `separation`, …): Points2D of every event of that
/// kind so far.
pub fn event_points(kind: &str) -> String {
    format!("{EVENT_POINTS}/{kind}")
}
