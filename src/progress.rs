//! Progress reporting with cancellation for long operations. Work is counted
//! in units (e.g. slices); the callback sees the finished fraction in [0, 1] at
//! most about 100 times, from whichever worker thread crosses a step, one call
//! at a time, and returns `false` to cancel. Cancellation is observed at the
//! next unit boundary and the operation then fails with `ErrorKind::Cancelled`,
//! writing no output.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Mutex;

use crate::{Error, ErrorKind, Result};

/// A progress callback: receives the finished fraction, returns `false` to cancel.
pub type Callback<'a> = &'a (dyn Fn(f64) -> bool + Sync);

/// Progress of one operation of `total` units.
pub struct Progress<'a> {
    callback: Option<Callback<'a>>,
    total: u64,
    done: AtomicU64,
    cancelled: AtomicBool,
    /// The last reported step (in hundredths), serialising callback calls.
    reported: Mutex<u64>,
}

impl<'a> Progress<'a> {
    /// Progress of `total` units reported to `callback` (none: only counting).
    pub fn new(total: u64, callback: Option<Callback<'a>>) -> Self {
        Progress {
            callback,
            total: total.max(1),
            done: AtomicU64::new(0),
            cancelled: AtomicBool::new(false),
            reported: Mutex::new(0),
        }
    }

    /// Progress that reports nowhere and never cancels.
    pub fn silent() -> Self {
        Self::new(1, None)
    }

    /// Records `units` more finished units; reports when a new percent is
    /// reached. Fails once the callback has asked to cancel.
    pub fn advance(&self, units: u64) -> Result<()> {
        self.check()?;
        let done = self.done.fetch_add(units, Ordering::Relaxed) + units;
        if let Some(cb) = self.callback {
            let step = (done.min(self.total) * 100) / self.total;
            let mut last = self.reported.lock().unwrap_or_else(|e| e.into_inner());
            // A callback that cancelled while this thread waited for the
            // lock is not called again.
            if step > *last && !self.cancelled.load(Ordering::Relaxed) {
                *last = step;
                if !cb(step as f64 / 100.0) {
                    self.cancelled.store(true, Ordering::Relaxed);
                }
            }
        }
        self.check()
    }

    /// Fails if the operation was cancelled.
    pub fn check(&self) -> Result<()> {
        if self.cancelled.load(Ordering::Relaxed) {
            Err(Error::new(
                ErrorKind::Cancelled,
                "cancelled by the progress callback",
            ))
        } else {
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicUsize;

    #[test]
    fn reports_each_percent_once_and_cancels() {
        let calls = AtomicUsize::new(0);
        let cb = |f: f64| {
            calls.fetch_add(1, Ordering::Relaxed);
            f < 0.5
        };
        let p = Progress::new(1000, Some(&cb));
        let mut result = Ok(());
        for _ in 0..1000 {
            result = p.advance(1);
            if result.is_err() {
                break;
            }
        }
        assert_eq!(result.unwrap_err().kind, ErrorKind::Cancelled);
        assert_eq!(calls.load(Ordering::Relaxed), 50);
        assert!(Progress::silent().advance(5).is_ok());
    }
}
