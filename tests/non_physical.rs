//! A result without physical meaning is an error naming where and why, never a number printed
//! with exit code 0: the mesh stiffness Σ F/δ of flanks that carry the load before the gear has
//! turned (material added beyond the involute) would be negative.

mod common;

use common::cli::gearscope;

#[test]
fn flanks_that_overlap_at_rest_give_no_negative_mesh_stiffness_but_an_error() {
    // Every pinion tooth 1000 µm thicker (the bound of the flank offsets): the flanks overlap by
    // a millimetre at the gear's rigid place, which `stiffness` printed as −4.04e7 N/m.
    let thicker = format!("[{}]", vec!["-1000"; 20].join(","));
    let set = format!("pinion.modification.flank_offsets_um={thicker}");
    let out = gearscope(&["stiffness", "--set", &set]);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert_eq!(out.status.code(), Some(1), "{stdout}{stderr}");
    assert!(!stdout.contains("-"), "a negative number printed: {stdout}");
    for needle in [
        "non-physical mesh stiffness",
        "pinion angle",
        "flank offsets",
    ] {
        assert!(stderr.contains(needle), "`{needle}` not in: {stderr}");
    }
}
