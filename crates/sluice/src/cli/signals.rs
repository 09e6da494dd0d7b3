//! SIGINT and SIGTERM: the first asks the run to stop after its step (it writes a
//! checkpoint and exits 128 + the signal number: 130 for SIGINT, 143 for SIGTERM); a
//! second one of either ends the process at once with the same code.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use signal_hook::consts::{SIGINT, SIGTERM};

/// The flags the signal handlers set.
pub struct Signals {
    /// Set by the first signal: the run stops after its step.
    pub stop: Arc<AtomicBool>,
    /// The number of the signal that set it.
    which: Arc<AtomicUsize>,
}

impl Signals {
    /// Installs the handlers.
    pub fn install() -> std::io::Result<Signals> {
        let stop = Arc::new(AtomicBool::new(false));
        let which = Arc::new(AtomicUsize::new(0));
        for sig in [SIGINT, SIGTERM] {
            // Registered first, so that it sees the flag as the previous signal left it:
            // set means this is the second signal.
            signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, Arc::clone(&stop))?;
            signal_hook::flag::register_usize(sig, Arc::clone(&which), sig as usize)?;
            signal_hook::flag::register(sig, Arc::clone(&stop))?;
        }
        Ok(Signals { stop, which })
    }

    /// The signal's name and the exit code for it (128 + its number).
    pub fn received(&self) -> (&'static str, u8) {
        match self.which.load(Ordering::Relaxed) as i32 {
            SIGTERM => ("SIGTERM", 143),
            _ => ("SIGINT", 130),
        }
    }
}
