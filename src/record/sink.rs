//! Where a recording goes: built in memory and saved atomically, or streamed to a viewer.
//!
//! A file recording is logged into a memory sink and encoded only when complete, into a
//! temporary file beside the target (`.NAME.partial-PID`) that is synced and then renamed over the
//! target. An interrupted or failed run therefore leaves the target untouched (absent, or the
//! previous complete file) and never a truncated file under the target's name. Encoding ourselves
//! rather than through the SDK's file sink also surfaces write errors (a full disk, say), which
//! the SDK's writer thread only logs.

use super::sdk_error;
use crate::{Error, Result};
use rerun::external::re_log_encoding::{CrateVersion, Encoder, EncodingOptions};
use rerun::log::LogMsg;
use rerun::sink::MemorySinkStorage;
use rerun::RecordingStream;
use std::io::Write;
use std::net::{TcpStream, ToSocketAddrs};
use std::path::Path;
use std::time::Duration;

/// The application id of every gearscope recording.
pub const APPLICATION_ID: &str = "gearscope";

/// How a file recording is cut into chunks: by size only (the SDK's default 2 MiB), never by
/// the clock. The SDK's default also flushes every 200 ms, so the same run gave different
/// chunks, and sizes, on a busy machine; now the same run is cut into the same chunks.
const FILE_BATCHING: rerun::log::ChunkBatcherConfig = rerun::log::ChunkBatcherConfig {
    flush_tick: Duration::MAX,
    ..rerun::log::ChunkBatcherConfig::DEFAULT
};

/// A recording stream whose messages stay in memory until [`save_atomically`] (or a test) takes
/// them.
pub fn memory_recording() -> Result<(RecordingStream, MemorySinkStorage)> {
    rerun::RecordingStreamBuilder::new(APPLICATION_ID)
        .batcher_config(FILE_BATCHING)
        .memory()
        .map_err(|e| sdk_error("in memory", e))
}

/// Encodes `messages` as an .rrd stream (compressed, with the footer) into `w`, returning it.
pub fn write_rrd<W: Write>(messages: &[LogMsg], w: W) -> Result<W> {
    let encode = |e: rerun::external::re_log_encoding::EncodeError| sdk_error("encoding", e);
    let mut encoder =
        Encoder::new_eager(CrateVersion::LOCAL, EncodingOptions::PROTOBUF_COMPRESSED, w)
            .map_err(encode)?;
    for m in messages {
        encoder.append(m).map_err(encode)?;
    }
    encoder.finish().map_err(encode)?;
    encoder.flush_blocking().map_err(encode)?;
    encoder.into_inner().map_err(encode)
}

pub use crate::output::write_atomically;

/// Takes everything logged to `storage`'s recording (flushing it first) and saves it to
/// `target` atomically ([`write_atomically`]). Returns the file size [bytes].
pub fn save_atomically(target: &Path, storage: &MemorySinkStorage) -> Result<u64> {
    let messages = storage.take();
    write_atomically(target, |w| write_rrd(&messages, w).map(|_| ()))
}

/// Host and port of a viewer address: `rerun+http://HOST:PORT/proxy` (the SDK's form) or
/// `HOST:PORT`; returns the SDK URL and the `HOST:PORT` part.
fn viewer_address(addr: &str) -> Result<(String, String)> {
    let bad = |why: &str| Error::out_of_range("--connect", addr, why);
    let rest = ["rerun+http://", "rerun+https://", "rerun://", "http://"]
        .iter()
        .find_map(|scheme| addr.strip_prefix(scheme));
    let (url, host_port) = match rest {
        Some(rest) => {
            let host_port = rest.split('/').next().unwrap_or_default().to_string();
            (addr.to_string(), host_port)
        }
        None => (format!("rerun+http://{addr}/proxy"), addr.to_string()),
    };
    if host_port
        .rsplit_once(':')
        .is_none_or(|(h, p)| h.is_empty() || p.parse::<u16>().is_err())
    {
        return Err(bad("an address HOST:PORT or rerun+http://HOST:PORT/proxy"));
    }
    Ok((url, host_port))
}

/// The SDK's default viewer address, `rerun+http://127.0.0.1:9876/proxy`.
pub fn default_viewer_url() -> String {
    format!(
        "rerun+http://127.0.0.1:{}/proxy",
        rerun::DEFAULT_SERVER_PORT
    )
}

/// A recording stream to a running viewer at `addr` (default: the SDK's). Fails with a clear
/// error within about `timeout` if nothing listens there, instead of buffering forever.
pub fn connect(addr: Option<&str>, timeout: Duration) -> Result<RecordingStream> {
    let default = default_viewer_url();
    let (url, host_port) = viewer_address(addr.unwrap_or(&default))?;
    let no_viewer = |reason: String| {
        Error::recording(
            format!("stream to {url}"),
            format!("{reason}; start a viewer first (`rerun`, or `rerun --port PORT`)"),
        )
    };
    let addrs: Vec<_> = host_port
        .to_socket_addrs()
        .map_err(|e| no_viewer(format!("cannot resolve {host_port}: {e}")))?
        .collect();
    let Some(stream) = addrs
        .iter()
        .find_map(|a| TcpStream::connect_timeout(a, timeout).ok())
    else {
        return Err(no_viewer(format!(
            "no viewer is listening on {host_port} (connect timeout {} s)",
            timeout.as_secs_f64()
        )));
    };
    // A plain-HTTP address must answer as an HTTP/2 server (a viewer's gRPC server does): a
    // server that accepts and never answers would otherwise take the whole recording silently.
    if url.starts_with("rerun+http://") || url.starts_with("http://") {
        answers_http2(stream, timeout).map_err(|why| no_viewer(format!("{host_port} {why}")))?;
    }
    rerun::RecordingStreamBuilder::new(APPLICATION_ID)
        .connect_grpc_opts(url.clone())
        .map_err(|e| no_viewer(e.to_string()))
}

/// The HTTP/2 client connection preface and an empty SETTINGS frame (RFC 9113 §3.4, §6.5).
const HTTP2_PREFACE: &[u8] = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n\0\0\0\x04\0\0\0\0\0";

/// Whether the server on `stream` answers the HTTP/2 preface within `timeout` with the frame an
/// HTTP/2 server sends first, its SETTINGS (frame type 4); else what it did instead.
fn answers_http2(mut stream: TcpStream, timeout: Duration) -> std::result::Result<(), String> {
    use std::io::Read as _;
    let seconds = timeout.as_secs_f64();
    let io = |e: std::io::Error| match e.kind() {
        std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut => {
            format!("accepted the connection but sent nothing within {seconds} s")
        }
        _ => format!("closed the connection ({e})"),
    };
    stream.set_write_timeout(Some(timeout)).map_err(io)?;
    stream.set_read_timeout(Some(timeout)).map_err(io)?;
    stream.write_all(HTTP2_PREFACE).map_err(io)?;
    let mut header = [0u8; 9];
    stream.read_exact(&mut header).map_err(io)?;
    if header[3] != 4 {
        return Err("answered, but not as a Rerun viewer's gRPC server (HTTP/2)".into());
    }
    Ok(())
}

/// Waits (at most `timeout`) until everything logged to a streaming recording has reached the
/// viewer; an error if the viewer went away or did not accept the data in time.
pub fn finish_stream(rec: &RecordingStream, timeout: Duration) -> Result<()> {
    rec.flush_with_timeout(timeout).map_err(|e| {
        Error::recording(
            format!(
                "stream to the viewer (after waiting up to {} s)",
                timeout.as_secs_f64()
            ),
            e,
        )
    })
}
