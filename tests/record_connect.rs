//! `record --connect` to a server that accepts the connection but never answers fails with a
//! clear message within seconds (it used to stream into the void for as long as the run took),
//! and to a real viewer's gRPC server (`rerun --serve-grpc`, the pip package of the SDK's
//! version) it streams the recording.
#![cfg(feature = "rerun")]

use std::io::Write as _;
use std::net::TcpListener;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

fn record_to(addr: &str) -> (Output, Duration) {
    let cache = std::env::temp_dir().join("gearscope-test-cache");
    let t0 = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args([
            "record", "--rpm", "2000", "--model", "linear", "--cycles", "1",
        ])
        .args(["--connect", addr])
        .env("GEARSCOPE_CACHE_DIR", cache)
        .output()
        .expect("run gearscope record");
    (out, t0.elapsed())
}

#[test]
fn a_server_that_accepts_and_never_answers_is_reported_within_seconds() {
    let listener = TcpListener::bind("127.0.0.1:0").expect("bind");
    let port = listener.local_addr().unwrap().port();
    // Accepts every connection and holds it open without a word.
    std::thread::spawn(move || {
        let mut held = Vec::new();
        for s in listener.incoming().flatten() {
            held.push(s);
        }
    });
    let (out, took) = record_to(&format!("rerun+http://127.0.0.1:{port}/proxy"));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{err}");
    assert!(
        err.contains(&format!("127.0.0.1:{port}")) && err.contains("sent nothing"),
        "{err}"
    );
    assert!(took < Duration::from_secs(20), "took {took:?}: {err}");
}

#[test]
fn a_server_that_answers_http1_is_not_taken_for_a_viewer() {
    let listener = TcpListener::bind("127.0.0.1:0").expect("bind");
    let port = listener.local_addr().unwrap().port();
    std::thread::spawn(move || {
        for mut s in listener.incoming().flatten() {
            let _ = s.write_all(b"HTTP/1.1 400 Bad Request\r\ncontent-length: 0\r\n\r\n");
        }
    });
    let (out, _) = record_to(&format!("rerun+http://127.0.0.1:{port}/proxy"));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{err}");
    assert!(err.contains("not as a Rerun viewer"), "{err}");
}

/// The pip package's `rerun` of the SDK's version: `$GEARSCOPE_RERUN_BIN` or the PATH's.
fn rerun_cli() -> Option<std::path::PathBuf> {
    let path = std::env::var_os("GEARSCOPE_RERUN_BIN")
        .map_or_else(|| "rerun".into(), std::path::PathBuf::from);
    let out = Command::new(&path).arg("--version").output().ok()?;
    let text = String::from_utf8_lossy(&out.stdout);
    (out.status.success() && text.contains("0.36.3")).then_some(path)
}

/// Ends the viewer's whole process group (the pip `rerun` is a launcher with a child).
struct Server(std::process::Child);

impl Drop for Server {
    fn drop(&mut self) {
        let _ = Command::new("kill")
            .args(["-TERM", "--", &format!("-{}", self.0.id())])
            .status();
        let _ = self.0.wait();
    }
}

#[test]
fn a_real_viewers_grpc_server_takes_the_stream() {
    use std::os::unix::process::CommandExt as _;
    let Some(rerun) = rerun_cli() else {
        const REQUIRE: &str = "GEARSCOPE_REQUIRE_VIEWER_TESTS";
        if std::env::var(REQUIRE).as_deref() == Ok("1") {
            panic!("no rerun 0.36.3 ($GEARSCOPE_RERUN_BIN or PATH) and {REQUIRE}=1");
        }
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED record --connect to a real viewer: no rerun 0.36.3 on the PATH \
             (pip install rerun-sdk==0.36.3, or GEARSCOPE_RERUN_BIN=VENV/bin/rerun)"
        );
        return;
    };
    let port = TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let _server = Server(
        Command::new(rerun)
            .args(["--serve-grpc", "--port", &port.to_string()])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .process_group(0)
            .spawn()
            .expect("start rerun --serve-grpc"),
    );
    // Until it listens (a Python launcher, then the server binary).
    let t0 = Instant::now();
    while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "rerun --serve-grpc did not listen"
        );
        std::thread::sleep(Duration::from_millis(200));
    }
    let (out, _) = record_to(&format!("rerun+http://127.0.0.1:{port}/proxy"));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("streamed"), "{err}");
}
