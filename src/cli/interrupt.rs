//! SIGINT (Ctrl-C) and SIGTERM: one handler for the whole process.
//!
//! By default a signal removes every output file being written ([`gearscope::output`]'s
//! temporaries) and exits with code 130, so nothing half-written is left under any name. A
//! command that can stop cleanly (the sweep: finish the speeds in flight, keep the finished
//! rows) asks for [`graceful`] handling: the first signal then only sets [`cancel_flag`], the
//! second exits as above.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

static CANCEL: OnceLock<Arc<AtomicBool>> = OnceLock::new();
static GRACEFUL: AtomicBool = AtomicBool::new(false);

/// The flag the first signal sets when the command handles it gracefully.
pub fn cancel_flag() -> Arc<AtomicBool> {
    Arc::clone(CANCEL.get_or_init(|| Arc::new(AtomicBool::new(false))))
}

/// Whether the first signal only sets [`cancel_flag`] (the command stops cleanly by itself).
pub fn graceful(on: bool) {
    GRACEFUL.store(on, Ordering::SeqCst);
}

/// Installs the handler (once, at start). A failure is reported, not fatal.
pub fn install() {
    let cancel = cancel_flag();
    if let Err(e) = ctrlc::set_handler(move || {
        if GRACEFUL.load(Ordering::SeqCst) && !cancel.swap(true, Ordering::SeqCst) {
            eprintln!("\ninterrupt: finishing the work in flight (Ctrl-C again to abort)");
            return;
        }
        let removed = gearscope::output::remove_in_flight();
        if removed > 0 {
            eprintln!("\ninterrupted: removed {removed} unfinished output file(s)");
        }
        std::process::exit(130);
    }) {
        eprintln!(
            "warning: signal handler not installed ({e}): an interrupt may leave temporary files"
        );
    }
}
