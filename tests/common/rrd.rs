//! Reading a saved recording back with the Rerun SDK's own decoder (tests of `record`, `sweep
//! --out` and the explorer's export).

use gearscope::record::paths;
use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};
use std::io::BufReader;
use std::path::Path;

/// The recording's data chunks (the recording store, not the blueprint), decoded from the file.
pub fn decode(path: &Path) -> Vec<Chunk> {
    let file = std::fs::File::open(path).expect("open rrd");
    let mut chunks = Vec::new();
    for msg in DecoderApp::decode_eager(BufReader::new(file)).expect("rrd header") {
        if let LogMsg::ArrowMsg(store, arrow) = msg.expect("decodable message") {
            if store.is_recording() {
                chunks.push(Chunk::from_arrow_msg(&arrow).expect("chunk"));
            }
        }
    }
    chunks
}

/// A chunk's entity path without its leading slash (as `record::paths` writes them).
pub fn entity(chunk: &Chunk) -> String {
    chunk
        .entity_path()
        .to_string()
        .trim_start_matches('/')
        .to_string()
}

/// (index, value) of every Scalars row of entity `path` on `timeline` (`paths::TIME` in ns,
/// `paths::RPM`), sorted by the index.
pub fn scalars_on(chunks: &[Chunk], path: &str, timeline: &'static str) -> Vec<(i64, f64)> {
    let component = rerun::Scalars::descriptor_scalars().component;
    let mut rows = Vec::new();
    for chunk in chunks
        .iter()
        .filter(|c| entity(c) == path && !c.is_static())
    {
        let times = chunk.iter_component_indices(timeline.into(), component);
        let values = chunk.iter_slices::<f64>(component);
        for ((t, _), v) in times.zip(values) {
            rows.push((t.as_i64(), v[0]));
        }
    }
    rows.sort_by_key(|r| r.0);
    rows
}

/// [`scalars_on`] the `time` timeline [ns].
pub fn scalars(chunks: &[Chunk], path: &str) -> Vec<(i64, f64)> {
    scalars_on(chunks, path, paths::TIME)
}
