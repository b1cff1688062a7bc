//! The disk cache of the flexibility tables under files that are not what they claim to be.
//!
//! A cache file's SHA-256 proves only that its payload is what was written, not that it is a
//! table of this gear: a file with a valid checksum over a table of another grid (2 + 1 points,
//! arrays of 4), a table holding NaN, of another depth, or another gear's file under this
//! name must be rebuilt, never indexed. And a cache file is read like an input file: a regular
//! file only (a FIFO would block the run for ever, a link to `/dev/zero` never ends), never
//! further than the largest table the key's grid makes; anything else is replaced, and no
//! temporary file is left behind where the table cannot be written.

use gearscope::compliance::cache::{self, CacheRead};
use gearscope::compliance::flexibility_table::FlankGrid;
use gearscope::compliance::{ComplianceSettings, FlexibilityTable};
use gearscope::contact::MeshKinematics;
use gearscope::geometry::{GearPair, Member};
use gearscope::Params;
use proptest::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::Duration;

/// A coarse mesh (fast in debug) cached in `dir`.
fn settings(dir: &Path) -> ComplianceSettings {
    ComplianceSettings {
        flank_segment: 0.3e-3,
        surface_segment: 1.0e-3,
        max_element_area: 8e-6,
        involute_points: 13,
        rounding_points: 4,
        use_cache: true,
        cache_dir: Some(dir.to_path_buf()),
        ..ComplianceSettings::default()
    }
}

fn kinematics() -> MeshKinematics {
    MeshKinematics::new(&GearPair::new(&Params::default())).unwrap()
}

/// The pinion's cache file in `dir`, its key and the grid its table must have.
fn pinion_file(dir: &Path) -> (PathBuf, [u8; 32], FlankGrid) {
    let (kin, st) = (kinematics(), settings(dir));
    let key = cache::table_key(&kin, Member::Pinion, &Params::default(), &st);
    let grid = cache::expected_grid(&kin, Member::Pinion, &st).unwrap();
    (cache::cache_path(dir, &key), key, grid)
}

/// The pinion's table of the coarse mesh, built once.
fn good_table() -> &'static FlexibilityTable {
    static T: OnceLock<FlexibilityTable> = OnceLock::new();
    T.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let (table, origin) = pinion_table(dir.path());
        assert!(!origin.from_cache);
        table
    })
}

/// The pinion's table through the cache in `dir`, and where it came from.
fn pinion_table(dir: &Path) -> (FlexibilityTable, cache::TableOrigin) {
    cache::table_for(
        &kinematics(),
        Member::Pinion,
        &Params::default(),
        &settings(dir),
    )
    .unwrap()
}

/// Asserts that the cache in `dir` builds the pinion's table (does not read it), that the
/// table is the good one and usable, and that the file is then a valid cache file.
fn rebuilt_and_replaced(dir: &Path, case: &str) {
    let (table, origin) = pinion_table(dir);
    assert!(!origin.from_cache, "{case}: the file was trusted");
    assert!(table == *good_table(), "{case}: another table came back");
    let s = 0.5 * (table.grid.s_start + table.grid.s_end);
    assert!(table.flexibility(0, s, s).is_finite(), "{case}");
    let (path, key, grid) = pinion_file(dir);
    assert!(
        matches!(
            cache::read_table(&path, &key, &grid, settings(dir).depth),
            CacheRead::Table(_)
        ),
        "{case}: the file was not replaced by a valid one"
    );
    assert_no_temporary_files(dir);
}

fn assert_no_temporary_files(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.contains(".tmp"), "left behind: {name}");
    }
}

/// The good table with its grid replaced by one of `involute` + `rounding` points and arrays
/// of the size that grid claims (the size check of the old decoder passes).
fn with_grid(involute: usize, rounding: usize) -> FlexibilityTable {
    let mut t = good_table().clone();
    t.grid.involute_points = involute;
    t.grid.rounding_points = rounding;
    let n = (involute + rounding).saturating_sub(1);
    t.loaded_tooth = vec![1e-10; n * n];
    t.neighbours = std::array::from_fn(|_| vec![1e-11; n * n]);
    t
}

#[test]
fn a_table_with_a_valid_checksum_but_a_small_grid_is_rebuilt_not_indexed() {
    for (involute, rounding) in [(2, 1), (0, 0), (1, 1)] {
        let dir = tempfile::tempdir().unwrap();
        let (path, key, _) = pinion_file(dir.path());
        let bytes = cache::encode_table(&key, &with_grid(involute, rounding)).unwrap();
        std::fs::write(&path, bytes).unwrap();
        rebuilt_and_replaced(dir.path(), &format!("{involute} + {rounding} points"));
    }
}

#[test]
fn a_table_with_a_valid_checksum_but_wrong_contents_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (path, key, grid) = pinion_file(dir.path());
    let depth = settings(dir.path()).depth;
    let good = good_table();
    let mut nan = good.clone();
    nan.neighbours[2][7] = f64::NAN;
    let mut deeper = good.clone();
    deeper.depth *= 2.0;
    let mut short = good.clone();
    short.loaded_tooth.pop();
    let mut moved = good.clone();
    moved.grid.s_end *= 1.01;
    let gear_key = cache::table_key(
        &kinematics(),
        Member::Gear,
        &Params::default(),
        &settings(dir.path()),
    );
    let cases: [(&str, Vec<u8>); 6] = [
        ("NaN", cache::encode_table(&key, &nan).unwrap()),
        ("depth", cache::encode_table(&key, &deeper).unwrap()),
        ("short array", cache::encode_table(&key, &short).unwrap()),
        ("grid positions", cache::encode_table(&key, &moved).unwrap()),
        (
            "small grid",
            cache::encode_table(&key, &with_grid(2, 1)).unwrap(),
        ),
        (
            "the gear's key",
            cache::encode_table(&gear_key, good).unwrap(),
        ),
    ];
    for (case, bytes) in cases {
        std::fs::write(&path, bytes).unwrap();
        match cache::read_table(&path, &key, &grid, depth) {
            CacheRead::Unusable(why) => assert!(!why.is_empty(), "{case}"),
            other => panic!("{case}: {other:?}"),
        }
    }
    std::fs::write(&path, cache::encode_table(&key, good).unwrap()).unwrap();
    assert!(matches!(
        cache::read_table(&path, &key, &grid, depth),
        CacheRead::Table(_)
    ));
    // End to end: a NaN in a file with a valid checksum is rebuilt.
    std::fs::write(&path, cache::encode_table(&key, &nan).unwrap()).unwrap();
    rebuilt_and_replaced(dir.path(), "NaN");
}

#[cfg(unix)]
#[test]
fn a_pipe_named_like_a_table_is_replaced_without_waiting_for_a_writer() {
    let dir = tempfile::tempdir().unwrap();
    let (path, _, _) = pinion_file(dir.path());
    let made = std::process::Command::new("mkfifo").arg(&path).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipped: mkfifo is not available");
        return;
    }
    good_table();
    let (tx, rx) = std::sync::mpsc::channel();
    let d = dir.path().to_path_buf();
    std::thread::spawn(move || {
        rebuilt_and_replaced(&d, "FIFO");
        let _ = tx.send(());
    });
    rx.recv_timeout(Duration::from_secs(300))
        .expect("the cache waited on the FIFO (or failed)");
    assert!(std::fs::metadata(&path).unwrap().is_file());
}

#[cfg(unix)]
#[test]
fn a_link_to_a_device_is_not_read_and_is_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let (path, key, grid) = pinion_file(dir.path());
    std::os::unix::fs::symlink("/dev/zero", &path).unwrap();
    match cache::read_table(&path, &key, &grid, settings(dir.path()).depth) {
        CacheRead::Unusable(why) => assert!(why.contains("not a regular file"), "{why}"),
        other => panic!("{other:?}"),
    }
    rebuilt_and_replaced(dir.path(), "link to /dev/zero");
}

#[test]
fn a_file_larger_than_any_table_of_the_key_is_not_read() {
    let dir = tempfile::tempdir().unwrap();
    let (path, key, grid) = pinion_file(dir.path());
    // 3 GB, sparse: nothing is written, and nothing may be read.
    std::fs::File::create(&path)
        .unwrap()
        .set_len(3_000_000_000)
        .unwrap();
    let started = std::time::Instant::now();
    match cache::read_table(&path, &key, &grid, settings(dir.path()).depth) {
        CacheRead::Unusable(why) => assert!(why.contains("3000000000 bytes"), "{why}"),
        other => panic!("{other:?}"),
    }
    assert!(started.elapsed() < Duration::from_secs(5));
    assert!(cache::max_file_bytes(&grid) < 1 << 20, "13 + 4 points");
    rebuilt_and_replaced(dir.path(), "3 GB file");
}

#[test]
fn a_directory_named_like_a_table_leaves_no_temporary_file_behind() {
    let dir = tempfile::tempdir().unwrap();
    let (path, _, _) = pinion_file(dir.path());
    std::fs::create_dir(&path).unwrap();
    let (table, origin) = pinion_table(dir.path());
    assert!(!origin.from_cache);
    assert!(table == *good_table());
    assert_no_temporary_files(dir.path());
    assert!(path.is_dir(), "a directory is left alone");
}

/// A table of `grid`, `depth`, arrays of `lens` with `values` cycled into them.
fn table_of(grid: FlankGrid, depth: f64, lens: [usize; 5], values: &[f64]) -> FlexibilityTable {
    let fill = |n: usize, k: usize| -> Vec<f64> {
        (0..n)
            .map(|i| {
                values
                    .get((i + k) % values.len().max(1))
                    .copied()
                    .unwrap_or(1e-10)
            })
            .collect()
    };
    FlexibilityTable {
        grid,
        depth,
        loaded_tooth: fill(lens[0], 0),
        neighbours: std::array::from_fn(|k| fill(lens[k + 1], k + 1)),
        nodes: 1,
        elements: 1,
        free_dofs: 1,
    }
}

fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => 1e-12..1e-8f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(-f64::INFINITY),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Whatever a file with a valid checksum holds, reading it never panics, and it is used
    /// exactly when its grid and depth are the settings' and its arrays are grid² finite values.
    #[test]
    fn a_file_with_a_valid_checksum_is_used_only_when_its_table_fits(
        involute in 0usize..16,
        rounding in 0usize..6,
        own_grid in any::<bool>(),
        own_depth in any::<bool>(),
        exact_lens in any::<bool>(),
        lens in proptest::array::uniform5(0usize..300),
        values in proptest::collection::vec(value(), 1..8),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let (_, key, expected) = pinion_file(dir.path());
        let depth = settings(dir.path()).depth;
        let grid = if own_grid {
            expected.clone()
        } else {
            FlankGrid { involute_points: involute, rounding_points: rounding, ..expected.clone() }
        };
        let n = (grid.involute_points + grid.rounding_points).saturating_sub(1);
        let lens = if exact_lens { [n * n; 5] } else { lens };
        let table = table_of(grid, if own_depth { depth } else { 2.0 * depth }, lens, &values);
        let fits = table.grid == expected
            && own_depth
            && lens.iter().all(|&l| l == n * n)
            && table.loaded_tooth.iter().chain(table.neighbours.iter().flatten()).all(|v| v.is_finite());
        let bytes = cache::encode_table(&key, &table).unwrap();
        let read = cache::check_file(&bytes, &key, &expected, depth);
        prop_assert_eq!(read.is_ok(), fits, "{:?}", read.as_ref().err());
        if let Ok(t) = read {
            let s = 0.5 * (t.grid.s_start + t.grid.s_end);
            prop_assert!(t.flexibility(1, s, t.grid.s_end).is_finite());
        }
    }
}
