//! Disk cache of the flexibility tables.
//!
//! Key: SHA-256 over the format version, the gear's closed-form geometry, the material, the
//! face width, the shaft radius and the mesh/grid/depth settings. File
//! `<dir>/flex-<key>.bin`: magic line, 32-byte key, 32-byte SHA-256 of the payload, payload (the
//! table as JSON). Only a regular file is read (a link is followed), and no further than the
//! largest table of the key's grid ([`max_file_bytes`]). A file whose key or checksum does not
//! match, that does not parse, or whose table is not of the grid and depth the settings give
//! (or holds a value that is not finite) is rebuilt and overwritten, never trusted; so is
//! anything else at the path (a pipe, a device; a directory is left alone), with a warning.
//! Directory: [`ComplianceSettings::cache_dir`], else `$GEARSCOPE_CACHE_DIR`, else
//! `$XDG_CACHE_HOME/gearscope`, else `~/.cache/gearscope`.

use super::flexibility_table::{build_table, flank_grid, FlankGrid, FlexibilityTable, NEIGHBOURS};
use super::settings::ComplianceSettings;
use crate::config::input_file::{read_bounded, ReadRefusal};
use crate::contact::MeshKinematics;
use crate::error::FeError;
use crate::geometry::{Member, ToothProfile};
use crate::params::Params;
use crate::{Error, Result};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
// std's Instant panics in a browser (wasm32); web_time is std's natively.
use web_time::Instant;

/// How a table was obtained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableOrigin {
    /// Read from the disk cache (else built).
    pub from_cache: bool,
    /// Build or load time.
    pub time: std::time::Duration,
}

const MAGIC: &[u8] = b"gearscope flexibility table v1\n";

/// The cache directory from the settings and the environment, if any can be named.
pub fn cache_dir(settings: &ComplianceSettings) -> Option<PathBuf> {
    if let Some(d) = &settings.cache_dir {
        return Some(d.clone());
    }
    let env = |k: &str| {
        std::env::var_os(k)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    env("GEARSCOPE_CACHE_DIR")
        .or_else(|| env("XDG_CACHE_HOME").map(|d| d.join("gearscope")))
        .or_else(|| env("HOME").map(|d| d.join(".cache").join("gearscope")))
}

/// The cache key of one gear's table.
pub fn table_key(
    kin: &MeshKinematics,
    member: Member,
    params: &Params,
    settings: &ComplianceSettings,
) -> [u8; 32] {
    let gear = kin.pair().member(member);
    let shaft = match member {
        Member::Pinion => params.pinion.shaft_radius,
        Member::Gear => params.gear.shaft_radius,
    };
    let mut h = Sha256::new();
    h.update(MAGIC);
    // The closed-form geometry fixes the outline; Debug prints every f64 round-trip exactly.
    h.update(format!("{gear:?}").as_bytes());
    h.update(format!("{:?}", params.material).as_bytes());
    h.update(kin.pair().face_width.to_le_bytes());
    h.update(shaft.to_le_bytes());
    let s = settings;
    for v in [
        s.flank_segment,
        s.surface_segment,
        s.far_teeth_coarsening,
        s.max_element_area,
        s.min_angle_deg,
        s.depth,
    ] {
        h.update(v.to_le_bytes());
    }
    h.update((s.involute_points as u64).to_le_bytes());
    h.update((s.rounding_points as u64).to_le_bytes());
    h.finalize().into()
}

fn hex(b: &[u8]) -> String {
    b.iter().map(|x| format!("{x:02x}")).collect()
}

/// Path of the cache file for `key` in `dir`.
pub fn cache_path(dir: &Path, key: &[u8; 32]) -> PathBuf {
    dir.join(format!("flex-{}.bin", hex(&key[..16])))
}

/// The largest cache file a table on `grid` can make [bytes]: the header, and the JSON of its
/// five arrays of `grid.len()²` numbers at 32 bytes each (a float prints in at most 24
/// characters and a comma), with 4 KiB for the grid and the counts. A file larger than this
/// is not a table of this key and is not read.
pub fn max_file_bytes(grid: &FlankGrid) -> u64 {
    let points = (grid.involute_points + grid.rounding_points).saturating_sub(1) as u64;
    let values = (NEIGHBOURS.len() as u64 + 1).saturating_mul(points.saturating_mul(points));
    ((MAGIC.len() + 64 + 4096) as u64).saturating_add(values.saturating_mul(32))
}

/// What the cache holds for one key.
#[derive(Debug)]
pub enum CacheRead {
    /// A valid table.
    Table(FlexibilityTable),
    /// No file: the table is built and written.
    Absent,
    /// A file that cannot be used (why, in words): it is ignored, the table built and the file
    /// replaced where it can be.
    Unusable(String),
}

/// Reads the table of `key` at `path`: only a regular file (a link is followed), read no
/// further than [`max_file_bytes`] of `grid`, and only a table of that grid and `depth`
/// ([`check_file`]).
pub fn read_table(path: &Path, key: &[u8; 32], grid: &FlankGrid, depth: f64) -> CacheRead {
    match read_bounded(path, max_file_bytes(grid)) {
        Ok(bytes) => match check_file(&bytes, key, grid, depth) {
            Ok(table) => CacheRead::Table(table),
            Err(why) => CacheRead::Unusable(why),
        },
        Err(ReadRefusal::NotFound) => CacheRead::Absent,
        Err(ReadRefusal::Refused(why)) => CacheRead::Unusable(why),
    }
}

/// The key of a cache file's bytes (the 32 bytes after the magic line); `None` if not one.
pub fn file_key(bytes: &[u8]) -> Option<[u8; 32]> {
    bytes.strip_prefix(MAGIC)?.get(..32)?.try_into().ok()
}

/// The grid a gear's table has with `settings` (what a cached table must match).
pub fn expected_grid(
    kin: &MeshKinematics,
    member: Member,
    settings: &ComplianceSettings,
) -> Result<FlankGrid> {
    flank_grid(member_profile(kin, member), settings)
}

/// A table from the bytes of a cache file (shipped with the web page, or built by an earlier
/// browser worker) for one gear of `kin` with `settings`; `None` unless [`check_file`] accepts it.
pub fn decode_table(
    bytes: &[u8],
    key: &[u8; 32],
    kin: &MeshKinematics,
    member: Member,
    settings: &ComplianceSettings,
) -> Option<FlexibilityTable> {
    let grid = expected_grid(kin, member, settings).ok()?;
    check_file(bytes, key, &grid, settings.depth).ok()
}

/// The table in the bytes of a cache file, or why it cannot be used: the magic line, the key,
/// the checksum of the payload, and then the table itself, since a checksum proves only that
/// the payload is what was written: its grid must be `grid`, its depth `depth`, its arrays
/// `grid.len()²` finite values ([`FlexibilityTable::check_shape`]).
pub fn check_file(
    bytes: &[u8],
    key: &[u8; 32],
    grid: &FlankGrid,
    depth: f64,
) -> Result<FlexibilityTable, String> {
    if bytes.len() as u64 > max_file_bytes(grid) {
        return Err(format!(
            "{} bytes, more than a table of this grid has",
            bytes.len()
        ));
    }
    let rest = bytes
        .strip_prefix(MAGIC)
        .ok_or("not a gearscope table file (no magic line)")?;
    if rest.len() < 64 {
        return Err("cut short in its header".into());
    }
    if &rest[..32] != key {
        return Err("the key it holds is not its name's".into());
    }
    let (sum, payload) = (&rest[32..64], &rest[64..]);
    let actual: [u8; 32] = Sha256::digest(payload).into();
    if actual != sum {
        return Err("its checksum does not match (a damaged file)".into());
    }
    let table: FlexibilityTable =
        serde_json::from_slice(payload).map_err(|e| format!("not a table ({e})"))?;
    table.check_shape(grid, depth)?;
    Ok(table)
}

/// Writes a table atomically (temporary file + rename); the temporary file is removed when the
/// rename fails (the path a directory, say).
pub fn write_table(path: &Path, key: &[u8; 32], table: &FlexibilityTable) -> Result<()> {
    let io = |source: std::io::Error| Error::Io {
        path: path.display().to_string(),
        source,
    };
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let bytes = encode_table(key, table)?;
    let tmp = path.with_extension(format!("tmp{}", std::process::id()));
    let written = write_new(&tmp, &bytes).and_then(|()| std::fs::rename(&tmp, path));
    if written.is_err() {
        // Whatever stands at `tmp` now is this process's own file, or nothing.
        let _ = std::fs::remove_file(&tmp);
    }
    written.map_err(io)
}

/// Writes `bytes` to a file that must not exist yet (so that nothing already at the temporary
/// path, a pipe say, is written through).
fn write_new(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let mut file = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)?;
    file.write_all(bytes)?;
    file.sync_all()
}

/// The bytes of a cache file: magic line, key, SHA-256 of the payload, payload (JSON).
pub fn encode_table(key: &[u8; 32], table: &FlexibilityTable) -> Result<Vec<u8>> {
    let payload = serde_json::to_vec(table).map_err(|source| FeError::Serialise { source })?;
    let sum: [u8; 32] = Sha256::digest(&payload).into();
    let mut bytes = Vec::with_capacity(MAGIC.len() + 64 + payload.len());
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(key);
    bytes.extend_from_slice(&sum);
    bytes.extend_from_slice(&payload);
    Ok(bytes)
}

/// The tooth profile of one gear of the pair.
fn member_profile(kin: &MeshKinematics, member: Member) -> &ToothProfile {
    match member {
        Member::Pinion => kin.pinion_profile(),
        Member::Gear => kin.gear_profile(),
    }
}

/// One gear's table: from the cache when a valid file exists, else built (and cached). A file
/// that is there but cannot be used is named in a warning on stderr and replaced.
pub fn table_for(
    kin: &MeshKinematics,
    member: Member,
    params: &Params,
    settings: &ComplianceSettings,
) -> Result<(FlexibilityTable, TableOrigin)> {
    let t0 = Instant::now();
    let key = table_key(kin, member, params, settings);
    let path = settings
        .use_cache
        .then(|| cache_dir(settings))
        .flatten()
        .map(|d| cache_path(&d, &key));
    if let Some(p) = &path {
        let grid = expected_grid(kin, member, settings)?;
        match read_table(p, &key, &grid, settings.depth) {
            CacheRead::Table(table) => {
                return Ok((
                    table,
                    TableOrigin {
                        from_cache: true,
                        time: t0.elapsed(),
                    },
                ))
            }
            CacheRead::Absent => {}
            CacheRead::Unusable(why) => {
                eprintln!(
                    "warning: cache file {}: {why}; the table is built again and the file replaced",
                    p.display()
                );
            }
        }
    }
    let shaft = match member {
        Member::Pinion => params.pinion.shaft_radius,
        Member::Gear => params.gear.shaft_radius,
    };
    let built = build_table(
        member_profile(kin, member),
        &params.material,
        kin.pair().face_width,
        shaft,
        settings,
    )?;
    if let Some(p) = &path {
        // A cache that cannot be written only costs the next run a rebuild.
        let _ = write_table(p, &key, &built.table);
    }
    Ok((
        built.table,
        TableOrigin {
            from_cache: false,
            time: t0.elapsed(),
        },
    ))
}
