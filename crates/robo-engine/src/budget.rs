//! A budget of work: a step count, a deadline and an interrupt flag, shared by a caller and the long loops
//! it starts (the evaluator, IK restarts, simulation steps, trajectory sampling). The default budget is
//! unlimited and costs one branch per check.
//!
//! Loops spend steps in chunks (`spend(n)`); a spent budget, a passed deadline or a raised interrupt makes
//! every later `spend` fail, so a loop stops within one chunk of the limit.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Why a budget stopped the work.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exhausted {
    /// More steps than the limit.
    Steps {
        /// the limit
        limit: u64,
    },
    /// The deadline passed.
    Time {
        /// the time limit
        limit: Duration,
    },
    /// The interrupt flag was raised (Ctrl-C).
    Interrupted,
}

#[derive(Debug)]
struct Inner {
    spent: AtomicU64,
    max_steps: u64,
    start: Instant,
    timeout: Option<Duration>,
    interrupt: Arc<AtomicBool>,
}

/// A shared budget; cloning shares it. `Budget::default()` is unlimited.
#[derive(Clone, Debug, Default)]
pub struct Budget(Option<Arc<Inner>>);

impl Budget {
    /// A budget of at most `max_steps` steps (None: no limit) and `timeout` of wall time from now (None: no
    /// limit), stopped early when `interrupt` is raised.
    pub fn new(max_steps: Option<u64>, timeout: Option<Duration>, interrupt: Arc<AtomicBool>) -> Budget {
        Budget(Some(Arc::new(Inner {
            spent: AtomicU64::new(0),
            max_steps: max_steps.unwrap_or(u64::MAX),
            start: Instant::now(),
            timeout,
            interrupt,
        })))
    }

    /// Spends `n` steps; fails once the steps, the time or the interrupt say stop.
    #[inline]
    pub fn spend(&self, n: u64) -> Result<(), Exhausted> {
        match &self.0 {
            None => Ok(()),
            Some(inner) => inner.spend(n),
        }
    }

    /// Steps spent so far.
    pub fn spent(&self) -> u64 {
        self.0.as_ref().map(|i| i.spent.load(Ordering::Relaxed)).unwrap_or(0)
    }

    /// How many steps may still be spent before the step limit (u64::MAX when unlimited).
    pub fn remaining_steps(&self) -> u64 {
        match &self.0 {
            None => u64::MAX,
            Some(i) => i.max_steps.saturating_sub(i.spent.load(Ordering::Relaxed)),
        }
    }
}

impl Inner {
    fn spend(&self, n: u64) -> Result<(), Exhausted> {
        if self.interrupt.load(Ordering::Relaxed) {
            return Err(Exhausted::Interrupted);
        }
        let before = self.spent.fetch_add(n, Ordering::Relaxed);
        if before.saturating_add(n) > self.max_steps {
            return Err(Exhausted::Steps { limit: self.max_steps });
        }
        if let Some(limit) = self.timeout {
            if self.start.elapsed() > limit {
                return Err(Exhausted::Time { limit });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unlimited_never_stops() {
        let b = Budget::default();
        assert!(b.spend(u64::MAX).is_ok());
        assert_eq!(b.remaining_steps(), u64::MAX);
    }

    #[test]
    fn steps_stop_exactly_at_the_limit() {
        let b = Budget::new(Some(10), None, Arc::default());
        assert!(b.spend(10).is_ok());
        assert_eq!(b.remaining_steps(), 0);
        assert_eq!(b.spend(1), Err(Exhausted::Steps { limit: 10 }));
    }

    #[test]
    fn time_and_interrupt_stop() {
        let b = Budget::new(None, Some(Duration::ZERO), Arc::default());
        std::thread::sleep(Duration::from_millis(2));
        assert!(matches!(b.spend(1), Err(Exhausted::Time { .. })));
        let flag = Arc::new(AtomicBool::new(false));
        let b = Budget::new(None, None, flag.clone());
        assert!(b.spend(1).is_ok());
        flag.store(true, Ordering::Relaxed);
        assert_eq!(b.clone().spend(1), Err(Exhausted::Interrupted));
    }
}
