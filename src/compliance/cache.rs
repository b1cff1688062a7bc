//! Disk cache of the flexibility tables.
//!
//! Key: SHA-256 over the format version, the gear's closed-form geometry, the material, the
//! face width, the shaft radius and the mesh/grid/depth settings. File
//! `<dir>/flex-<key>.bin`: magic line, 32-byte key, 32-byte SHA-256 of the payload, payload (the
//! table as JSON). A file whose key or checksum does not match, or that does not parse, is
//! rebuilt and overwritten, never trusted. Directory: [`ComplianceSettings::cache_dir`], else
//! `$GEARSCOPE_CACHE_DIR`, else `$XDG_CACHE_HOME/gearscope`, else `~/.cache/gearscope`.

use super::flexibility_table::{build_table, FlexibilityTable};
use super::settings::ComplianceSettings;
use crate::contact::MeshKinematics;
use crate::error::FeError;
use crate::geometry::Member;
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

/// Reads a table; `None` if absent, stale, corrupt or unreadable.
pub fn read_table(path: &Path, key: &[u8; 32]) -> Option<FlexibilityTable> {
    decode_table(&std::fs::read(path).ok()?, key)
}

/// The key of a cache file's bytes (the 32 bytes after the magic line); `None` if not one.
pub fn file_key(bytes: &[u8]) -> Option<[u8; 32]> {
    bytes.strip_prefix(MAGIC)?.get(..32)?.try_into().ok()
}

/// A table from the bytes of a cache file (shipped with the web page, or built by an earlier
/// browser worker); `None` if the key or checksum does not match or it does not parse.
pub fn decode_table(bytes: &[u8], key: &[u8; 32]) -> Option<FlexibilityTable> {
    let rest = bytes.strip_prefix(MAGIC)?;
    if rest.len() < 64 || &rest[..32] != key {
        return None;
    }
    let (sum, payload) = (&rest[32..64], &rest[64..]);
    let actual: [u8; 32] = Sha256::digest(payload).into();
    if actual != sum {
        return None;
    }
    let table: FlexibilityTable = serde_json::from_slice(payload).ok()?;
    let n = table.grid.len();
    let sizes_ok = table.loaded_tooth.len() == n * n
        && table.neighbours.iter().all(|v| v.len() == n * n)
        && table.loaded_tooth.iter().all(|v| v.is_finite());
    sizes_ok.then_some(table)
}

/// Writes a table atomically (temporary file + rename).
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
    std::fs::write(&tmp, &bytes).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(io)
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

/// One gear's table: from the cache when a valid file exists, else built (and cached).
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
        if let Some(table) = read_table(p, &key) {
            return Ok((
                table,
                TableOrigin {
                    from_cache: true,
                    time: t0.elapsed(),
                },
            ));
        }
    }
    let profile = match member {
        Member::Pinion => kin.pinion_profile(),
        Member::Gear => kin.gear_profile(),
    };
    let shaft = match member {
        Member::Pinion => params.pinion.shaft_radius,
        Member::Gear => params.gear.shaft_radius,
    };
    let built = build_table(
        profile,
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
